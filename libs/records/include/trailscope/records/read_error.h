// The error every reader of run outputs throws on missing or malformed input: the message names the
// file and, where there is one, the 1-based line ("frames.jsonl:12: 'seq' must be an integer").
#pragma once

#include <stdexcept>
#include <string>

namespace trailscope::records {

class ReadError : public std::runtime_error {
 public:
  // line = 0 when the problem is not tied to a line (missing file, unreadable image).
  ReadError(const std::string& file, int line, const std::string& message);

  const std::string& file() const { return file_; }
  int line() const { return line_; }
  // The message without the "file:line: " prefix.
  const std::string& detail() const { return detail_; }

 private:
  std::string file_;
  int line_;
  std::string detail_;
};

}  // namespace trailscope::records
