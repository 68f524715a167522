#include "trailscope/records/json_syntax.h"

#include <set>

namespace trailscope::records {
namespace {

// Recursive-descent recogniser for RFC 8259 (values are checked, not built).
class Checker {
 public:
  Checker(std::string_view text, const JsonSyntaxOptions& options)
      : text_(text), options_(options) {}

  bool Run() {
    SkipSpace();
    if (!Value(0)) return false;
    SkipSpace();
    if (pos_ != text_.size()) return Fail("unexpected text after the JSON value");
    return true;
  }

  JsonSyntaxError error() const {
    JsonSyntaxError e;
    e.line = 1;
    size_t line_start = 0;
    for (size_t i = 0; i < error_pos_ && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++e.line;
        line_start = i + 1;
      }
    }
    e.column = static_cast<int>(error_pos_ - line_start) + 1;
    e.message = message_;
    return e;
  }

 private:
  bool Fail(const std::string& message) {
    if (message_.empty()) {
      message_ = message;
      error_pos_ = pos_;
    }
    return false;
  }
  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  void SkipSpace() {
    while (!AtEnd() && (Peek() == ' ' || Peek() == '\t' || Peek() == '\n' || Peek() == '\r'))
      ++pos_;
  }
  bool Literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return Fail("invalid literal");
    pos_ += word.size();
    return true;
  }

  bool Value(int depth) {
    if (depth > options_.max_depth) return Fail("nesting deeper than the allowed maximum");
    switch (Peek()) {
      case '{':
        return Object(depth + 1);
      case '[':
        return Array(depth + 1);
      case '"':
        return String(nullptr);
      case 't':
        return Literal("true");
      case 'f':
        return Literal("false");
      case 'n':
        return Literal("null");
      case '\0':
        if (AtEnd()) return Fail("unexpected end of input, expected a value");
        return Fail("unexpected character, expected a value");
      default:
        if (Peek() == '-' || (Peek() >= '0' && Peek() <= '9')) return Number();
        return Fail(std::string("unexpected character '") + Peek() + "', expected a value");
    }
  }

  // Consumes the opening bracket; true (and consumes it) when the closing one follows at once.
  bool OpenEmpty(char close) {
    ++pos_;
    SkipSpace();
    if (Peek() != close) return false;
    ++pos_;
    return true;
  }

  // After a member or element: ',' → *more = true; the closing bracket → *more = false.
  bool Separator(char close, const char* message, bool* more) {
    SkipSpace();
    if (Peek() == ',') {
      ++pos_;
      SkipSpace();
      *more = true;
      return true;
    }
    if (Peek() != close) return Fail(message);
    ++pos_;
    *more = false;
    return true;
  }

  bool Object(int depth) {
    if (OpenEmpty('}')) return true;
    std::set<std::string> keys;
    for (bool more = true; more;) {
      if (Peek() != '"') return Fail("expected a quoted key");
      const size_t key_pos = pos_;
      std::string key;
      if (!String(&key)) return false;
      if (options_.reject_duplicate_keys && !keys.insert(key).second) {
        pos_ = key_pos;
        return Fail("duplicate key \"" + key + "\"");
      }
      SkipSpace();
      if (Peek() != ':') return Fail("expected ':' after the key");
      ++pos_;
      SkipSpace();
      if (!Value(depth) || !Separator('}', "expected ',' or '}' in an object", &more)) {
        return false;
      }
    }
    return true;
  }

  bool Array(int depth) {
    if (OpenEmpty(']')) return true;
    for (bool more = true; more;) {
      if (!Value(depth) || !Separator(']', "expected ',' or ']' in an array", &more)) return false;
    }
    return true;
  }

  static bool IsHex(char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
  }

  // Checks a string; when `raw` is given, collects its bytes (escapes kept verbatim: good enough
  // to compare keys).
  bool String(std::string* raw) {
    ++pos_;  // '"'
    while (true) {
      if (AtEnd()) return Fail("unterminated string");
      const char c = text_[pos_];
      if (c == '"') {
        ++pos_;
        return true;
      }
      if (static_cast<unsigned char>(c) < 0x20) return Fail("control character in a string");
      if (c == '\\') {
        if (raw) raw->push_back(c);
        ++pos_;
        const char e = Peek();
        if (e == 'u') {
          for (int i = 1; i <= 4; ++i) {
            if (pos_ + i >= text_.size() || !IsHex(text_[pos_ + i]))
              return Fail("invalid \\u escape");
          }
        } else if (std::string_view("\"\\/bfnrt").find(e) == std::string_view::npos || AtEnd()) {
          return Fail("invalid escape in a string");
        }
      }
      if (raw) raw->push_back(text_[pos_]);
      ++pos_;
    }
  }

  bool Digits() {
    if (!(Peek() >= '0' && Peek() <= '9')) return Fail("expected a digit");
    while (Peek() >= '0' && Peek() <= '9') ++pos_;
    return true;
  }

  bool Number() {
    if (Peek() == '-') ++pos_;
    if (Peek() == '0') {
      ++pos_;
      if (Peek() >= '0' && Peek() <= '9') return Fail("leading zero in a number");
    } else if (!Digits()) {
      return false;
    }
    if (Peek() == '.') {
      ++pos_;
      if (!Digits()) return false;
    }
    if (Peek() == 'e' || Peek() == 'E') {
      ++pos_;
      if (Peek() == '+' || Peek() == '-') ++pos_;
      if (!Digits()) return false;
    }
    return true;
  }

  std::string_view text_;
  const JsonSyntaxOptions& options_;
  size_t pos_ = 0;
  size_t error_pos_ = 0;
  std::string message_;
};

}  // namespace

bool CheckJsonSyntax(std::string_view text, JsonSyntaxError* error,
                     const JsonSyntaxOptions& options) {
  Checker checker(text, options);
  if (checker.Run()) return true;
  if (error) *error = checker.error();
  return false;
}

}  // namespace trailscope::records
