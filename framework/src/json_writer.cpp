#include <trailscope/json_writer.h>

#include <cmath>
#include <cstdio>

namespace trailscope {

void JsonWriter::separator() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_.empty()) {
    if (!first_.back()) out_ += ',';
    first_.back() = false;
  }
}

JsonWriter& JsonWriter::begin_object() { separator(), out_ += '{', first_.push_back(true); return *this; }
JsonWriter& JsonWriter::end_object() { out_ += '}', first_.pop_back(); return *this; }
JsonWriter& JsonWriter::begin_array() { separator(), out_ += '[', first_.push_back(true); return *this; }
JsonWriter& JsonWriter::end_array() { out_ += ']', first_.pop_back(); return *this; }

JsonWriter& JsonWriter::key(const std::string& k) {
  separator();
  out_ += '"' + escape(k) + "\":";
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::value(double v) {
  separator();
  if (!std::isfinite(v)) {
    out_ += "null";
  } else {
    char buf[32];
    // 9 significant digits: enough to compare runs bit for bit in practice, short enough to read.
    std::snprintf(buf, sizeof buf, "%.9g", v);
    out_ += buf;
  }
  return *this;
}

JsonWriter& JsonWriter::value(int64_t v) { separator(), out_ += std::to_string(v); return *this; }
JsonWriter& JsonWriter::value(bool v) { separator(), out_ += v ? "true" : "false"; return *this; }
JsonWriter& JsonWriter::value(const std::string& v) { separator(), out_ += '"' + escape(v) + '"'; return *this; }
JsonWriter& JsonWriter::null() { separator(), out_ += "null"; return *this; }

JsonWriter& JsonWriter::array(const std::vector<double>& values) {
  begin_array();
  for (double v : values) value(v);
  return end_array();
}

std::string JsonWriter::escape(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out;
}

}  // namespace trailscope
