// libFuzzer harness: the graph loader (trailscope::host::load_graph: YAML, keys, types, plugins,
// connections, the plan). It must never crash, hang or throw; a refusal comes with diagnostics, an
// accepted graph has its nodes planned with every connection pointing at an earlier node (or a
// back edge).
#include <trailscope/host/graph.h>
#include <trailscope/host/registry.h>

#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace trailscope::host;
  // One registry for the process: plugins from the build tree are loaded once, as in a run.
  static PluginRegistry* registry = new PluginRegistry({});
  const std::string path = trailscope::fuzz::WriteFile("graph.yaml", data, size);
  GraphOverrides ov;
  ov.input = (trailscope::fuzz::ScratchDir() / "input").string();
  ov.output = (trailscope::fuzz::ScratchDir() / "out").string();
  ValidatedGraph g;
  std::vector<Diagnostic> diagnostics;
  if (!load_graph(path, ov, registry, &g, &diagnostics)) {
    if (diagnostics.empty()) trailscope::fuzz::Finding("refused without a diagnostic");
    return 0;
  }
  for (size_t i = 0; i < g.nodes.size(); ++i)
    for (const Connection& c : g.nodes[i].inputs)
      if (c.from_node < 0 || static_cast<size_t>(c.from_node) >= g.nodes.size() ||
          (!c.back_edge && static_cast<size_t>(c.from_node) >= i))
        trailscope::fuzz::Finding("node " + std::to_string(i) + " input '" + c.port +
                                  "' from node " + std::to_string(c.from_node) +
                                  " breaks the topological order");
  return 0;
}
