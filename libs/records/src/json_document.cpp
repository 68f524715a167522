#include "json_document.h"

#include <charconv>
#include <cmath>
#include <limits>

#include "trailscope/records/json_syntax.h"
#include "trailscope/records/number_format.h"
#include "trailscope/records/read_error.h"

namespace trailscope::records::internal {
namespace {

// yaml-cpp marks quoted scalars with the tag "!" and plain ones with "?"; after the syntax check
// a plain scalar is a JSON number, true, false or null.
bool IsPlainScalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }
bool IsQuotedScalar(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "!"; }

}  // namespace

YAML::Node ParseJson(std::string_view text, const JsonSource& source) {
  JsonSyntaxError error;
  if (!CheckJsonSyntax(text, &error)) {
    throw ReadError(
        source.file, source.first_line + error.line - 1,
        "malformed JSON at column " + std::to_string(error.column) + ": " + error.message);
  }
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw ReadError(source.file, source.first_line + e.mark.line, "JSON parse error: " + e.msg);
  }
}

JsonObject::JsonObject(YAML::Node node, const JsonSource& source, std::string path)
    : node_(std::move(node)), source_(source), path_(std::move(path)) {
  if (!node_.IsMap()) {
    throw ReadError(source_.file, source_.first_line,
                    (path_.empty() ? std::string("expected a JSON object")
                                   : "'" + path_ + "' must be an object"));
  }
}

std::string JsonObject::Name(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void JsonObject::Fail(const std::string& key, const std::string& message) const {
  throw ReadError(source_.file, source_.first_line, "'" + Name(key) + "' " + message);
}

bool JsonObject::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

bool JsonObject::HasValue(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n && !n.IsNull();
}

YAML::Node JsonObject::Get(const std::string& key) const {
  YAML::Node n = node_[key];
  if (!n) Fail(key, "is missing");
  return n;
}

int64_t JsonObject::Int(const std::string& key) const {
  const YAML::Node n = Get(key);
  const std::string& text = n.IsScalar() ? n.Scalar() : std::string();
  int64_t value = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  if (!IsPlainScalar(n) || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    Fail(key, "must be an integer");
  }
  return value;
}

double JsonObject::Number(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (n.IsNull()) return std::numeric_limits<double>::quiet_NaN();
  double value = 0.0;
  if (!IsPlainScalar(n) || !ParseDouble(n.Scalar(), &value)) Fail(key, "must be a number or null");
  if (!std::isfinite(value)) Fail(key, "is out of the range of a double");
  return value;
}

bool JsonObject::Bool(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (IsPlainScalar(n) && n.Scalar() == "true") return true;
  if (IsPlainScalar(n) && n.Scalar() == "false") return false;
  Fail(key, "must be true or false");
}

std::string JsonObject::String(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!IsQuotedScalar(n)) Fail(key, "must be a string");
  return n.Scalar();
}

std::optional<std::string> JsonObject::OptionalString(const std::string& key) const {
  if (!HasValue(key)) return std::nullopt;
  return String(key);
}

void JsonObject::Numbers(const std::string& key, double* out, size_t count) const {
  const YAML::Node n = Get(key);
  if (!n.IsSequence() || n.size() != count) {
    Fail(key, "must be an array of " + std::to_string(count) + " numbers");
  }
  for (size_t i = 0; i < count; ++i) {
    const YAML::Node element = n[i];
    if (element.IsNull()) {
      out[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    if (!IsPlainScalar(element) || !ParseDouble(element.Scalar(), &out[i]) ||
        !std::isfinite(out[i])) {
      Fail(key, "must be an array of " + std::to_string(count) + " numbers");
    }
  }
}

std::optional<JsonObject> JsonObject::OptionalObject(const std::string& key) const {
  if (!HasValue(key)) return std::nullopt;
  return Object(key);
}

JsonObject JsonObject::Object(const std::string& key) const {
  const YAML::Node n = Get(key);
  if (!n.IsMap()) Fail(key, "must be an object");
  return JsonObject(n, source_, Name(key));
}

void ForEachJsonLine(std::istream& in, const std::string& name,
                     const std::function<void(const JsonObject&)>& fn) {
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const JsonSource source{name, line_number};
    fn(JsonObject(ParseJson(line, source), source, ""));
  }
}

}  // namespace trailscope::records::internal
