// A small streaming JSON writer for run outputs (frames.jsonl, keyframes.jsonl, summary.json). Numbers that
// are not finite are written as null, since JSON has no NaN.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace trailscope {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double v);
  JsonWriter& value(int64_t v);
  JsonWriter& value(int v) { return value(static_cast<int64_t>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(const std::string& v);
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& null();
  JsonWriter& array(const std::vector<double>& values);
  const std::string& str() const { return out_; }
  void clear() { out_.clear(), first_.clear(), after_key_ = false; }

  static std::string escape(const std::string& s);

 private:
  void separator();
  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written in it yet
  bool after_key_ = false;
};

}  // namespace trailscope
