// Node parameters (docs/architecture.md, "Nodes"): each declared in the node's contract with type,
// default, range and one line of doc. The framework validates graph values against the declaration
// before configure() is called, so a node reads fully resolved, type-checked values.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace trailscope {

enum class ParamType { kBool, kInt, kDouble, kString, kPath, kEnum };
const char* to_string(ParamType t);

using ParamValue = std::variant<bool, int64_t, double, std::string>;
std::string format_param(const ParamValue& v);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  ParamValue default_value;
  std::optional<double> min, max;    // inclusive range, for kInt and kDouble
  std::vector<std::string> choices;  // for kEnum
  std::string doc;                   // one line
  // Empty when v is acceptable; otherwise a message such as "must be in [0, 1], got 3".
  std::string check(const ParamValue& v) const;
};

class Params {
 public:
  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  // Typed getters; throw std::logic_error naming the parameter when it is missing or of another
  // type (a bug in the node: the framework has already checked the graph's values against the
  // contract).
  bool get_bool(const std::string& name) const;
  int64_t get_int(const std::string& name) const;
  double get_double(const std::string& name) const;              // accepts an int value too
  const std::string& get_string(const std::string& name) const;  // kString, kPath (absolute), kEnum
  const std::map<std::string, ParamValue>& values() const { return values_; }

 private:
  const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

}  // namespace trailscope
