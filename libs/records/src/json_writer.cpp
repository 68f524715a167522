#include "trailscope/records/json_writer.h"

#include <cmath>
#include <stdexcept>

#include "trailscope/records/number_format.h"

namespace trailscope::records {

JsonWriter::JsonWriter(std::ostream& out, JsonWriterOptions options)
    : out_(out), options_(options) {
  if (options_.float_decimals < -1 || options_.float_decimals > 17) {
    throw std::invalid_argument("JsonWriterOptions: float_decimals must be -1 or 0..17");
  }
  if (options_.indent < 0) throw std::invalid_argument("JsonWriterOptions: indent must be >= 0");
}

std::string JsonWriter::Quote(std::string_view text) {
  static const char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size() + 2);
  out.push_back('"');
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += "\\u00";
          out.push_back(kHex[(c >> 4) & 0xf]);
          out.push_back(kHex[c & 0xf]);
        } else {
          out.push_back(c);
        }
    }
  }
  out.push_back('"');
  return out;
}

void JsonWriter::NewLine() {
  if (options_.indent == 0) return;
  out_ << '\n' << std::string(stack_.size() * static_cast<size_t>(options_.indent), ' ');
}

void JsonWriter::BeforeValue() {
  if (complete_) throw std::invalid_argument("JsonWriter: the top-level value is already complete");
  if (stack_.empty()) return;
  if (stack_.back() == Scope::kObject) {
    if (!expect_value_) throw std::invalid_argument("JsonWriter: a key is due inside an object");
    expect_value_ = false;
    return;
  }
  if (has_items_.back()) out_ << ',';
  has_items_.back() = true;
  NewLine();
}

void JsonWriter::WriteScalar(const std::string& text) {
  BeforeValue();
  out_ << text;
  if (stack_.empty()) complete_ = true;
}

JsonWriter& JsonWriter::Open(Scope scope, char bracket) {
  BeforeValue();
  out_ << bracket;
  stack_.push_back(scope);
  has_items_.push_back(false);
  return *this;
}

JsonWriter& JsonWriter::Close(Scope scope, char bracket) {
  if (stack_.empty() || stack_.back() != scope || expect_value_) {
    throw std::invalid_argument(std::string("JsonWriter: '") + bracket +
                                "' without an open scope of that kind (or right after a key)");
  }
  const bool had_items = has_items_.back();
  stack_.pop_back();
  has_items_.pop_back();
  if (had_items) NewLine();
  out_ << bracket;
  if (stack_.empty()) complete_ = true;
  return *this;
}

JsonWriter& JsonWriter::BeginObject() { return Open(Scope::kObject, '{'); }
JsonWriter& JsonWriter::BeginArray() { return Open(Scope::kArray, '['); }
JsonWriter& JsonWriter::EndObject() { return Close(Scope::kObject, '}'); }
JsonWriter& JsonWriter::EndArray() { return Close(Scope::kArray, ']'); }

JsonWriter& JsonWriter::Key(std::string_view key) {
  if (stack_.empty() || stack_.back() != Scope::kObject || expect_value_) {
    throw std::invalid_argument("JsonWriter: Key outside an object or twice in a row");
  }
  if (has_items_.back()) out_ << ',';
  has_items_.back() = true;
  NewLine();
  out_ << Quote(key) << (options_.indent > 0 ? ": " : ":");
  expect_value_ = true;
  return *this;
}

JsonWriter& JsonWriter::Null() {
  WriteScalar("null");
  return *this;
}

JsonWriter& JsonWriter::Bool(bool value) {
  WriteScalar(value ? "true" : "false");
  return *this;
}

JsonWriter& JsonWriter::Int(int64_t value) {
  WriteScalar(std::to_string(value));
  return *this;
}

JsonWriter& JsonWriter::Uint(uint64_t value) {
  WriteScalar(std::to_string(value));
  return *this;
}

JsonWriter& JsonWriter::Double(double value) {
  if (options_.float_decimals >= 0) return Double(value, options_.float_decimals);
  WriteScalar(std::isfinite(value) ? FormatShortest(value) : "null");
  return *this;
}

JsonWriter& JsonWriter::Double(double value, int decimals) {
  if (decimals < 0 || decimals > 17) {
    throw std::invalid_argument("JsonWriter::Double: decimals must be in 0..17");
  }
  WriteScalar(std::isfinite(value) ? FormatFixed(value, decimals) : "null");
  return *this;
}

JsonWriter& JsonWriter::String(std::string_view value) {
  BeforeValue();
  out_ << Quote(value);
  if (stack_.empty()) complete_ = true;
  return *this;
}

}  // namespace trailscope::records
