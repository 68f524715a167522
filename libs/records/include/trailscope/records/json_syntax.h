// Strict RFC 8259 syntax check of a JSON text.
//
// yaml-cpp reads JSON (JSON is a subset of YAML 1.2) but is lenient: it accepts `{"a":1 "b":2}`
// (the value becomes the string `1 "b":2`), `{"a":}`, trailing garbage after the closing brace,
// duplicate keys and raw control characters. The run-output readers therefore check each text
// with this validator first, so malformed input is reported (with its line and column) instead
// of silently misread, and only then let yaml-cpp build the tree.
#pragma once

#include <string>
#include <string_view>

namespace trailscope::records {

struct JsonSyntaxError {
  int line = 0;    // 1-based, within the text
  int column = 0;  // 1-based byte column
  std::string message;
};

struct JsonSyntaxOptions {
  // Maximum nesting of objects and arrays (guards the recursion against hostile input).
  int max_depth = 64;
  // Reject an object with the same key twice (yaml-cpp would keep one silently).
  bool reject_duplicate_keys = true;
};

// True when `text` is exactly one JSON value with optional surrounding whitespace. On failure
// fills *error (if given) with the position of the first problem.
bool CheckJsonSyntax(std::string_view text, JsonSyntaxError* error,
                     const JsonSyntaxOptions& options = {});

}  // namespace trailscope::records
