#include <trailscope/contract.h>
#include <trailscope/node.h>
#include <trailscope/params.h>

#include <cmath>
#include <set>
#include <sstream>

namespace trailscope {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kDouble:
      return "double";
    case ParamType::kString:
      return "string";
    case ParamType::kPath:
      return "path";
    case ParamType::kEnum:
      return "enum";
  }
  return "?";
}

std::string format_param(const ParamValue& v) {
  std::ostringstream os;
  if (auto b = std::get_if<bool>(&v))
    os << (*b ? "true" : "false");
  else if (auto i = std::get_if<int64_t>(&v))
    os << *i;
  else if (auto d = std::get_if<double>(&v))
    os << *d;
  else
    os << std::get<std::string>(v);
  return os.str();
}

static std::string range_text(const ParamSpec& s) {
  std::ostringstream os;
  os << "[" << (s.min ? format_param(*s.min) : "-inf") << ", "
     << (s.max ? format_param(*s.max) : "inf") << "]";
  return os.str();
}

std::string ParamSpec::check(const ParamValue& v) const {
  switch (type) {
    case ParamType::kBool:
      if (!std::holds_alternative<bool>(v))
        return "must be a bool (true/false), got '" + format_param(v) + "'";
      return {};
    case ParamType::kInt: {
      if (!std::holds_alternative<int64_t>(v))
        return "must be an integer, got '" + format_param(v) + "'";
      const double x = static_cast<double>(std::get<int64_t>(v));
      if ((min && x < *min) || (max && x > *max))
        return "must be in " + range_text(*this) + ", got " + format_param(v);
      return {};
    }
    case ParamType::kDouble: {
      double x;
      if (auto i = std::get_if<int64_t>(&v))
        x = static_cast<double>(*i);
      else if (auto d = std::get_if<double>(&v))
        x = *d;
      else
        return "must be a number, got '" + format_param(v) + "'";
      if (!std::isfinite(x)) return "must be finite, got " + format_param(v);
      if ((min && x < *min) || (max && x > *max))
        return "must be in " + range_text(*this) + ", got " + format_param(v);
      return {};
    }
    case ParamType::kString:
    case ParamType::kPath:
      if (!std::holds_alternative<std::string>(v))
        return "must be a string, got '" + format_param(v) + "'";
      return {};
    case ParamType::kEnum: {
      if (!std::holds_alternative<std::string>(v))
        return "must be a string, got '" + format_param(v) + "'";
      const auto& s = std::get<std::string>(v);
      for (const auto& c : choices)
        if (c == s) return {};
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      return "must be one of {" + list + "}, got '" + s + "'";
    }
  }
  return "unknown parameter type";
}

const ParamValue& Params::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end())
    throw std::logic_error("parameter '" + name + "' is not declared in the contract");
  return it->second;
}

bool Params::get_bool(const std::string& name) const {
  if (auto b = std::get_if<bool>(&at(name))) return *b;
  throw std::logic_error("parameter '" + name + "' is not a bool");
}
int64_t Params::get_int(const std::string& name) const {
  if (auto i = std::get_if<int64_t>(&at(name))) return *i;
  throw std::logic_error("parameter '" + name + "' is not an int");
}
double Params::get_double(const std::string& name) const {
  const auto& v = at(name);
  if (auto d = std::get_if<double>(&v)) return *d;
  if (auto i = std::get_if<int64_t>(&v)) return static_cast<double>(*i);
  throw std::logic_error("parameter '" + name + "' is not a number");
}
const std::string& Params::get_string(const std::string& name) const {
  if (auto s = std::get_if<std::string>(&at(name))) return *s;
  throw std::logic_error("parameter '" + name + "' is not a string");
}

const char* to_string(SyncPolicy s) {
  switch (s) {
    case SyncPolicy::kTrigger:
      return "trigger";
    case SyncPolicy::kExact:
      return "exact";
    case SyncPolicy::kLatestBefore:
      return "latest_before";
    case SyncPolicy::kQueue:
      return "queue";
  }
  return "?";
}

bool parse_sync_policy(const std::string& s, SyncPolicy* out) {
  if (s == "trigger")
    *out = SyncPolicy::kTrigger;
  else if (s == "exact")
    *out = SyncPolicy::kExact;
  else if (s == "latest_before")
    *out = SyncPolicy::kLatestBefore;
  else if (s == "queue")
    *out = SyncPolicy::kQueue;
  else
    return false;
  return true;
}

void NodeContract::param_bool(const std::string& n, bool def, const std::string& doc_line) {
  params.push_back({n, ParamType::kBool, def, {}, {}, {}, doc_line});
}
void NodeContract::param_int(const std::string& n, int64_t def, std::optional<double> lo,
                             std::optional<double> hi, const std::string& doc_line) {
  params.push_back({n, ParamType::kInt, def, lo, hi, {}, doc_line});
}
void NodeContract::param_double(const std::string& n, double def, std::optional<double> lo,
                                std::optional<double> hi, const std::string& doc_line) {
  params.push_back({n, ParamType::kDouble, def, lo, hi, {}, doc_line});
}
void NodeContract::param_string(const std::string& n, const std::string& def,
                                const std::string& doc_line) {
  params.push_back({n, ParamType::kString, def, {}, {}, {}, doc_line});
}
void NodeContract::param_path(const std::string& n, const std::string& def,
                              const std::string& doc_line) {
  params.push_back({n, ParamType::kPath, def, {}, {}, {}, doc_line});
}
void NodeContract::param_enum(const std::string& n, const std::string& def,
                              std::vector<std::string> choices, const std::string& doc_line) {
  params.push_back({n, ParamType::kEnum, def, {}, {}, std::move(choices), doc_line});
}

const InputSpec* NodeContract::find_input(const std::string& port) const {
  for (const auto& i : inputs)
    if (i.name == port) return &i;
  return nullptr;
}
const OutputSpec* NodeContract::find_output(const std::string& port) const {
  for (const auto& o : outputs)
    if (o.name == port) return &o;
  return nullptr;
}
const ParamSpec* NodeContract::find_param(const std::string& n) const {
  for (const auto& p : params)
    if (p.name == n) return &p;
  return nullptr;
}

std::string NodeContract::check() const {
  if (name.empty()) return "contract has no name";
  std::set<std::string> seen;
  int triggers = 0;
  for (const auto& i : inputs) {
    if (!seen.insert("in:" + i.name).second) return "input '" + i.name + "' declared twice";
    if (i.sync == SyncPolicy::kTrigger) ++triggers;
  }
  // None: a source, whose inputs graph files may feed only through back edges.
  if (triggers > 1)
    return "at most one input may be the trigger, found " + std::to_string(triggers);
  for (const auto& o : outputs)
    if (!seen.insert("out:" + o.name).second) return "output '" + o.name + "' declared twice";
  for (const auto& p : params) {
    if (!seen.insert("param:" + p.name).second) return "parameter '" + p.name + "' declared twice";
    if (auto e = p.check(p.default_value); !e.empty()) return "default of '" + p.name + "' " + e;
  }
  return {};
}

Node::~Node() = default;
Status Node::finish(Outputs&) { return Status::Ok(); }
NodeContext::~NodeContext() = default;

}  // namespace trailscope
