// A node class's contract (docs/architecture.md, "Nodes"): its ports with type keys, the trigger,
// each input's sync policy, every parameter. It drives graph validation and `trailscope inspect`.
#pragma once

#include <trailscope/params.h>
#include <trailscope/port.h>

#include <cstdint>
#include <string>
#include <vector>

namespace trailscope {

enum class SyncPolicy { kTrigger, kExact, kLatestBefore, kQueue };
const char* to_string(SyncPolicy s);
bool parse_sync_policy(const std::string& s, SyncPolicy* out);

enum class DropPolicy { kOldest, kNewest };

struct InputSpec {
  std::string name;
  std::string type_key;
  std::string doc;
  bool required = true;
  SyncPolicy sync = SyncPolicy::kExact;
  double max_age_ms = 0;  // latest_before: older packets count as absent; 0 = no limit
  int queue_size = 16;    // queue: bound of the FIFO
  DropPolicy drop = DropPolicy::kOldest;
};

struct OutputSpec {
  std::string name;
  std::string type_key;
  std::string doc;
};

class NodeContract {
 public:
  std::string name;  // the node class, e.g. "detector_swarm"
  std::string doc;
  std::vector<InputSpec> inputs;
  std::vector<OutputSpec> outputs;
  std::vector<ParamSpec> params;
  // Slow nodes (mapping, ground segmentation) run on their own thread behind a latest-only queue in
  // realtime mode; in replay they run inline like every node.
  bool slow = false;

  // Builders: `c.input<Frame>("frames", "...").sync = SyncPolicy::kTrigger;`
  template <class T>
  InputSpec& input(const std::string& port, const std::string& doc_line,
                   SyncPolicy sync = SyncPolicy::kExact, bool required = true) {
    inputs.push_back({port, T::kTypeKey, doc_line, required, sync});
    return inputs.back();
  }
  template <class T>
  OutputSpec& output(const std::string& port, const std::string& doc_line) {
    outputs.push_back({port, T::kTypeKey, doc_line});
    return outputs.back();
  }
  // The same, from a typed port constant (port.h): the name and type come from one declaration.
  template <class T>
  InputSpec& input(InputPort<T> port, const std::string& doc_line,
                   SyncPolicy sync = SyncPolicy::kExact, bool required = true) {
    return input<T>(port.name, doc_line, sync, required);
  }
  template <class T>
  OutputSpec& output(OutputPort<T> port, const std::string& doc_line) {
    return output<T>(port.name, doc_line);
  }
  void param_bool(const std::string& n, bool def, const std::string& doc_line);
  void param_int(const std::string& n, int64_t def, std::optional<double> lo,
                 std::optional<double> hi, const std::string& doc_line);
  void param_double(const std::string& n, double def, std::optional<double> lo,
                    std::optional<double> hi, const std::string& doc_line);
  void param_string(const std::string& n, const std::string& def, const std::string& doc_line);
  // A path; relative values in a graph file are relative to that file's folder.
  void param_path(const std::string& n, const std::string& def, const std::string& doc_line);
  void param_enum(const std::string& n, const std::string& def, std::vector<std::string> choices,
                  const std::string& doc_line);

  // A source: no input is declared as the trigger (inputs it has can only be fed by back edges).
  bool is_source() const {
    for (const auto& i : inputs)
      if (i.sync == SyncPolicy::kTrigger) return false;
    return true;
  }
  const InputSpec* find_input(const std::string& port) const;
  const OutputSpec* find_output(const std::string& port) const;
  const ParamSpec* find_param(const std::string& n) const;
  // Empty when the contract is well formed (unique names, at most one trigger, valid defaults).
  std::string check() const;
};

}  // namespace trailscope
