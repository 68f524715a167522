// Status: the result of a framework or node call (docs/architecture.md, "Errors"). Algorithm
// outcomes (no plane, tracking lost) are data in packets; a Status error means the call failed.
#pragma once

#include <string>
#include <utility>

namespace trailscope {

class Status {
 public:
  enum class Code { kOk, kError, kEndOfStream };

  Status() = default;
  static Status Ok() { return {}; }
  static Status Error(std::string message) { return Status(Code::kError, std::move(message)); }
  // Returned by a source node when it has no more packets to produce.
  static Status EndOfStream() { return Status(Code::kEndOfStream, "end of stream"); }

  bool ok() const { return code_ == Code::kOk; }
  bool end_of_stream() const { return code_ == Code::kEndOfStream; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

}  // namespace trailscope
