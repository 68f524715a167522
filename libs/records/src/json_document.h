// Internal: strict JSON parsing through yaml-cpp, and typed field access whose errors name the
// file, line and key ("frames.jsonl:12: 'trail.peak' must be a number or null").
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <istream>
#include <optional>
#include <string>
#include <string_view>

namespace trailscope::records::internal {

// Where a JSON text came from, for error messages.
struct JsonSource {
  std::string file;
  int first_line = 1;  // line of the text's first character in the file
};

// Checks `text` with CheckJsonSyntax, then parses it with yaml-cpp. Throws ReadError (with the
// file and the line of the problem) on malformed input.
YAML::Node ParseJson(std::string_view text, const JsonSource& source);

// Typed access to the members of a JSON object; `path` is the dotted name of the object ("" at
// the top) used in messages.
class JsonObject {
 public:
  JsonObject(YAML::Node node, const JsonSource& source, std::string path);

  bool Has(const std::string& key) const;
  // Present and not null.
  bool HasValue(const std::string& key) const;

  int64_t Int(const std::string& key) const;
  double Number(const std::string& key) const;  // null → NaN
  bool Bool(const std::string& key) const;
  std::string String(const std::string& key) const;
  std::optional<std::string> OptionalString(const std::string& key) const;  // missing/null → none
  // A fixed-length array of numbers (null elements → NaN).
  void Numbers(const std::string& key, double* out, size_t count) const;
  // A nested object; missing or null → std::nullopt.
  std::optional<JsonObject> OptionalObject(const std::string& key) const;
  JsonObject Object(const std::string& key) const;

  const YAML::Node& node() const { return node_; }
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  std::string Name(const std::string& key) const;

 private:
  YAML::Node Get(const std::string& key) const;  // throws when missing

  YAML::Node node_;
  JsonSource source_;
  std::string path_;
};

// Calls `fn` with each non-blank line of `in` parsed as a JSON object (JSON Lines); errors name
// `name` and the line.
void ForEachJsonLine(std::istream& in, const std::string& name,
                     const std::function<void(const JsonObject&)>& fn);

}  // namespace trailscope::records::internal
