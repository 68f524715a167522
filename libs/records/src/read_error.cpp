#include "trailscope/records/read_error.h"

namespace trailscope::records {
namespace {

std::string Compose(const std::string& file, int line, const std::string& message) {
  return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message;
}

}  // namespace

ReadError::ReadError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(Compose(file, line, message)),
      file_(file),
      line_(line),
      detail_(message) {}

}  // namespace trailscope::records
