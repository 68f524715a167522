// A small streaming JSON writer, for frames.jsonl / keyframes.jsonl / summary.json (the run sink
// and the runner write them with it) and the eval report's JSON tables.
//
//   JsonWriter w(out);                       // one top-level value per writer
//   w.BeginObject();
//   w.Key("seq").Int(42);
//   w.Key("trail").BeginObject().Key("centroid").BeginArray().Double(3.5).Double(NAN).EndArray();
//   w.EndObject();
//   w.EndObject();                           // → {"seq":42,"trail":{"centroid":[3.5,null]}}
//   out << '\n';                             // frames.jsonl: one writer per line
//
// - Doubles: NaN and ±inf are written as null (JSON has no such numbers; the readers turn null
//   back into NaN). Finite doubles use the shortest text that reads back exactly
//   (FormatShortest), or fixed notation with `decimals` digits after the point, per writer
//   (Options::float_decimals) or per value (Double(v, decimals)). Locale-independent, and -0 is
//   written as 0, so equal outputs compare byte-equal (docs/conventions.md, "Seeds and
//   determinism").
// - Strings and keys are escaped: \" \\ \b \f \n \r \t, other bytes below 0x20 as \u00XX; all
//   other bytes (UTF-8) pass through unchanged.
// - Misuse (a value where a key is due, EndArray closing an object, a second top-level value, a
//   key outside an object) throws std::invalid_argument: it is a bug in the caller.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace trailscope::records {

struct JsonWriterOptions {
  // Digits after the decimal point for Double(v); −1 = shortest round-trip text.
  int float_decimals = -1;
  // Spaces per nesting level; 0 writes everything on one line (frames.jsonl needs 0).
  int indent = 0;
};

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out, JsonWriterOptions options = {});

  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(std::string_view key);

  JsonWriter& Null();
  JsonWriter& Bool(bool value);
  JsonWriter& Int(int64_t value);
  JsonWriter& Uint(uint64_t value);
  JsonWriter& Double(double value);                // writer's default format
  JsonWriter& Double(double value, int decimals);  // fixed, 0..17 decimals
  JsonWriter& String(std::string_view value);

  // True once one complete top-level value has been written.
  bool Complete() const { return complete_; }

  // The JSON string literal (with quotes) for `text`.
  static std::string Quote(std::string_view text);

 private:
  enum class Scope { kObject, kArray };
  void BeforeValue();  // commas, indentation, key/value order checks
  void NewLine();
  JsonWriter& Open(Scope scope, char bracket);
  JsonWriter& Close(Scope scope, char bracket);
  void WriteScalar(const std::string& text);

  std::ostream& out_;
  JsonWriterOptions options_;
  std::vector<Scope> stack_;
  std::vector<bool> has_items_;  // per open scope
  bool expect_value_ = false;    // a key was written, its value is due
  bool complete_ = false;
};

}  // namespace trailscope::records
