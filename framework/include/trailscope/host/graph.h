// Graph files (docs/conventions.md, "Graph files"): parsing with positions, whole-file validation
// that reports every problem at once with file:line:column, and the validated plan that the
// schedulers run.
#pragma once

#include <trailscope/contract.h>
#include <trailscope/host/registry.h>
#include <trailscope/params.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace trailscope::host {

struct Diagnostic {
  std::string file;
  int line = 0, column = 0;  // 1-based; 0 = no position
  std::string message;
  std::string str() const;  // "file:line:column: error: message"
};

// What the command line contributes to a graph.
struct GraphOverrides {
  std::optional<std::string> input, camera, output;  // ${input}, ${camera}, ${output}
  std::optional<uint64_t> seed;
  std::vector<std::string> sets;                  // "node.param=value"
  std::vector<std::string> plugin_paths;          // --plugin-path
  std::map<std::string, std::string> sink_flags;  // e.g. save_masks=true, applied to every sink_run
};

enum class OnError { kFail, kSkip };

struct Connection {
  std::string port;    // input port of the consuming node
  int from_node = -1;  // index into ValidatedGraph::nodes
  std::string from_port;
  InputSpec spec;  // contract spec with the graph's overrides applied
  // `back_edge: true`: the packet the producer emitted for the previous frame (absent on frame 0;
  // in realtime its latest packet). Not an edge for the cycle check, so a loop through it is
  // allowed.
  bool back_edge = false;
};

struct PlannedNode {
  std::string id;
  std::string plugin, node_class;
  const NodeClassInfo* cls = nullptr;
  Params params;
  std::vector<Connection> inputs;  // connected inputs only
  OnError on_error = OnError::kFail;
  // Watchdog: a process() call longer than this ends the run with a report naming the node and
  // frame (crash_report.h); 0 = no limit.
  double timeout_ms = 0;
  // A source runs once per round without a trigger: its contract declares no trigger input (its
  // inputs, if any, can only be back edges).
  bool is_source() const { return cls && cls->contract.is_source(); }
};

struct ValidatedGraph {
  std::string file, dir;
  uint64_t seed = 0;
  std::string camera_path;  // resolved (may be empty: none given)
  std::vector<std::string> search_paths;
  std::vector<PlannedNode> nodes;                // in topological order
  std::map<std::string, std::string> variables;  // input, camera, output, graph_dir
};

// Reads, checks and plans a graph file. Returns false with every problem found in *diagnostics.
bool load_graph(const std::string& file, const GraphOverrides& overrides, PluginRegistry* registry,
                ValidatedGraph* graph, std::vector<Diagnostic>* diagnostics);

// A node's parameters as a graph file's `params:` block gives them: the contract's defaults, then
// each value of the YAML mapping `yaml_text` (variables substituted, converted, range-checked,
// relative paths against base_dir). load_graph uses the same code, so the node harness
// (trailscope/testing/node_harness.h) reports what a graph file would. False with every problem in
// *diagnostics, positioned in `source`.
bool ParseNodeParams(const NodeContract& contract, const std::string& node_id,
                     const std::string& yaml_text, const std::string& source,
                     const std::map<std::string, std::string>& variables,
                     const std::string& base_dir, Params* params,
                     std::vector<Diagnostic>* diagnostics);

}  // namespace trailscope::host
