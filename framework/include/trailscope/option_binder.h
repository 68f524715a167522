// OptionBinder (docs/architecture.md, "Nodes"): declares an algorithm core's Options fields as node
// parameters and fills an Options from the resolved Params. The defaults come from a default-
// constructed Options, so the core's struct stays the one place where a default lives; the node
// adapter only names, bounds and documents each field.
//
//   static const OptionBinder<SwarmOptions>& binder() {
//     static const OptionBinder<SwarmOptions> b = [] {
//       OptionBinder<SwarmOptions> b;
//       b.real("tau", [](SwarmOptions& o) -> double& { return o.field.tau; }, 0, 1, "field time
//       constant"); return b;
//     }();
//     return b;
//   }
//   contract(): binder().declare(&c);
//   configure(): SwarmOptions o = binder().apply(params);
//                if (!binder().IsValid(o, params, &why)) return Status::Error(why);
#pragma once

#include <trailscope/contract.h>
#include <trailscope/params.h>

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace trailscope {

template <class O>
class OptionBinder {
 public:
  // A floating-point field.
  template <class F>
  OptionBinder& real(const std::string& name, F ref, std::optional<double> lo,
                     std::optional<double> hi, const std::string& doc) {
    O d;
    specs_.push_back({name, ParamType::kDouble, static_cast<double>(ref(d)), lo, hi, {}, doc});
    applies_.push_back([name, ref](O& o, const Params& p) {
      using T = std::remove_reference_t<decltype(ref(o))>;
      ref(o) = static_cast<T>(p.get_double(name));
    });
    return *this;
  }
  // An integer field (int, int64_t, ...).
  template <class F>
  OptionBinder& integer(const std::string& name, F ref, std::optional<double> lo,
                        std::optional<double> hi, const std::string& doc) {
    O d;
    specs_.push_back({name, ParamType::kInt, static_cast<int64_t>(ref(d)), lo, hi, {}, doc});
    applies_.push_back([name, ref](O& o, const Params& p) {
      using T = std::remove_reference_t<decltype(ref(o))>;
      ref(o) = static_cast<T>(p.get_int(name));
    });
    return *this;
  }
  OptionBinder& flag(const std::string& name, std::function<bool&(O&)> ref,
                     const std::string& doc) {
    O d;
    specs_.push_back({name, ParamType::kBool, ref(d), {}, {}, {}, doc});
    applies_.push_back([name, ref](O& o, const Params& p) { ref(o) = p.get_bool(name); });
    return *this;
  }
  // An enum field, offered as named choices.
  template <class F, class E>
  OptionBinder& choice(const std::string& name, F ref, std::vector<std::pair<std::string, E>> names,
                       const std::string& doc) {
    O d;
    std::string def;
    std::vector<std::string> choices;
    for (const auto& [s, e] : names) {
      choices.push_back(s);
      if (e == ref(d)) def = s;
    }
    if (def.empty()) throw std::logic_error("option '" + name + "': the default has no name");
    specs_.push_back({name, ParamType::kEnum, def, {}, {}, choices, doc});
    applies_.push_back([name, ref, names](O& o, const Params& p) {
      const std::string& v = p.get_string(name);
      for (const auto& [s, e] : names)
        if (s == v) ref(o) = e;
    });
    return *this;
  }

  void declare(NodeContract* c) const {
    for (const auto& s : specs_) c->params.push_back(s);
  }
  // Options with every bound field set from params (unbound fields keep their defaults).
  O apply(const Params& params, O base = O()) const {
    for (const auto& a : applies_) a(base, params);
    return base;
  }
  // Whether o, made by apply(params, base), passes the core's own rule (O's `bool
  // IsValid(std::string* why) const`). When it does not, *why is the core's message led by the node
  // parameters it is about, because a user writes the graph's keys, not the core's field names:
  //   parameter 'nu' = 1: trail_fraction_of_max must be in [0, 1)
  // A parameter is named when putting it alone back to its value in base silences that message or
  // turns it into another. base (the defaults) is valid, so a single bad value names just that one;
  // a rule between two (lo < hi) names each that alone fixes it. Nothing is named when the message
  // does not come from the parameters alone (the node changed o after apply) or no single one
  // silences it: then *why is the core's message as it is.
  bool IsValid(const O& o, const Params& params, std::string* why, const O& base = O()) const {
    std::string message;
    if (o.IsValid(&message)) return true;
    *why = message;
    std::string from_params;
    if (apply(params, base).IsValid(&from_params) || from_params != message) return false;
    std::string named;
    int count = 0;
    for (size_t i = 0; i < applies_.size(); ++i) {
      O other = base;
      for (size_t j = 0; j < applies_.size(); ++j)
        if (j != i) applies_[j](other, params);
      std::string other_message;
      if (!other.IsValid(&other_message) && other_message == message) continue;
      const std::string& name = specs_[i].name;
      named += std::string(count++ ? ", " : "") + "'" + name + "'";
      if (params.has(name)) named += " = " + format_param(params.values().at(name));
    }
    if (count) *why = (count == 1 ? "parameter " : "parameters ") + named + ": " + message;
    return false;
  }

  const std::vector<ParamSpec>& specs() const { return specs_; }

 private:
  std::vector<ParamSpec> specs_;
  std::vector<std::function<void(O&, const Params&)>> applies_;
};

}  // namespace trailscope
