// Graph files: validation reads the whole file and reports every problem at once with line:column.
#include <gtest/gtest.h>

#include "graph_test_util.h"

using namespace trailscope;
using namespace trailscope::testing;

namespace {

bool has(const std::vector<host::Diagnostic>& d, int line, const std::string& text) {
  for (const auto& x : d)
    if ((line == 0 || x.line == line) && x.message.find(text) != std::string::npos) return true;
  return false;
}

std::string dump(const std::vector<host::Diagnostic>& d) {
  std::string s;
  for (const auto& x : d) s += x.str() + "\n";
  return s;
}

TEST(GraphValidation, ReportsEveryMistakeAtOnceWithPositions) {
  TempDir dir;
  const std::string file = dir.file("bad.yaml", R"(trailscope: 1
seed: 7
colour: blue
nodes:
  - id: src
    plugin: test_nodes
    plugin_typo: 3
    node: synthetic_source
    params: { frames: many, fps: 5000 }
  - id: est
    plugin: random_estimator_missing
  - id: est2
    plugin: test_nodes
    node: random_estimator
    inputs: { frames: src/nope, extra: src/frames }
  - id: slow
    plugin: test_nodes
    node: slow_node
    inputs: { frames: { from: src/frames, sync: sometimes } }
    on_error: explode
  - id: out
    plugin: sink_run
    inputs: { frames: est2/trail }
  - id: lonely
    plugin: test_nodes
    node: fast_node
)");
  GraphRun r = run_graph(file, {}, false, false);
  EXPECT_FALSE(r.valid);
  const auto& d = r.diagnostics;
  EXPECT_TRUE(has(d, 3, "unknown top-level key 'colour'")) << dump(d);
  EXPECT_TRUE(has(d, 7, "unknown node key 'plugin_typo'")) << dump(d);
  EXPECT_TRUE(has(d, 9, "'frames' must be an integer, got 'many'")) << dump(d);
  EXPECT_TRUE(has(d, 9, "'fps' must be in [1, 1000], got 5000")) << dump(d);
  EXPECT_TRUE(has(d, 11, "unknown plugin 'random_estimator_missing'")) << dump(d);
  EXPECT_TRUE(has(d, 15, "has no output port 'nope'")) << dump(d);
  EXPECT_TRUE(has(d, 15, "unknown input port 'extra'")) << dump(d);
  EXPECT_TRUE(has(d, 19, "'sync' must be trigger, exact, latest_before or queue")) << dump(d);
  EXPECT_TRUE(has(d, 20, "'on_error' must be 'fail' or 'skip'")) << dump(d);
  EXPECT_TRUE(
      has(d, 23, "takes trailscope.Frame/1 but est2/trail gives trailscope.TrailEstimate/1"))
      << dump(d);
  EXPECT_TRUE(has(d, 24, "node 'lonely' (fast_node): required input 'frames'")) << dump(d);
  for (const auto& x : d) {
    EXPECT_GT(x.line, 0) << x.str();
    EXPECT_GT(x.column, 0) << x.str();
  }
  EXPECT_EQ(d.size(), 11u) << dump(d);
}

// Issue 18: each of these was reported valid, and the run then called the sink 0 times with ok:
// true.
TEST(GraphValidation, AnInputWhoseFromIsNotNodePortIsAnError) {
  for (const auto& [from, expected] : std::vector<std::pair<std::string, std::string>>{
           {"{ from: }", "got nothing"},
           {"{ from: ~ }", "got nothing"},
           {"{ from: [src/frames, 2] }", "got a list"},
           {"{ from: { a: { b: src/frames } } }", "got a mapping"},
           {"{ from: {} }", "got a mapping"}}) {
    TempDir dir;
    const std::string file = dir.file("g.yaml", R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
  - id: out
    plugin: sink_run
    inputs:
      frames: )" + from + "\n");
    GraphRun r = run_graph(file, {}, false, false);
    EXPECT_FALSE(r.valid) << from;
    EXPECT_TRUE(has(r.diagnostics, 9,
                    "input 'frames' of node 'out': 'from' must be node/port, " + expected))
        << from << "\n"
        << dump(r.diagnostics);
    for (const auto& x : r.diagnostics) EXPECT_GT(x.column, 0) << x.str();
  }
}

TEST(GraphValidation, DuplicateKeysAnywhereAreErrors) {
  TempDir dir;
  const std::string file = dir.file("g.yaml", R"(trailscope: 1
seed: 1
seed: 2
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
    params: { frames: 3, frames: 5 }
  - id: out
    plugin: sink_run
    inputs: { frames: src/frames }
    inputs: { frames: { from: src/frames, sync: trigger, sync: exact } }
)");
  GraphRun r = run_graph(file, {}, false, false);
  EXPECT_FALSE(r.valid);
  const auto& d = r.diagnostics;
  EXPECT_TRUE(has(d, 3, "duplicate key 'seed' (first given at line 2)")) << dump(d);
  EXPECT_TRUE(has(d, 8, "duplicate key 'frames' (first given at line 8)")) << dump(d);
  EXPECT_TRUE(has(d, 12, "duplicate key 'inputs' (first given at line 11)")) << dump(d);
  EXPECT_TRUE(has(d, 12, "duplicate key 'sync' (first given at line 12)")) << dump(d);
  // The same key in different mappings is no duplicate.
  const std::string good = dir.file("good.yaml", R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
    params: { frames: 3 }
  - id: out
    plugin: sink_run
    inputs: { frames: src/frames }
)");
  EXPECT_TRUE(run_graph(good, {}, false, false).valid);
}

TEST(GraphValidation, AHugeValueIsNotEchoedWhole) {
  TempDir dir;
  const std::string huge(1 << 20, 'x');
  const std::string file = dir.file("g.yaml",
                                    "trailscope: 1\nnodes:\n  - id: src\n"
                                    "    plugin: test_nodes\n    node: synthetic_source\n"
                                    "    params: { frames: " +
                                        huge + " }\n");
  GraphRun r = run_graph(file, {}, false, false);
  EXPECT_FALSE(r.valid);
  ASSERT_EQ(r.diagnostics.size(), 1u) << r.diagnostics.size();
  const std::string& m = r.diagnostics[0].message;
  EXPECT_LT(m.size(), 1000u);
  EXPECT_EQ(m.rfind("node 'src' parameter 'frames'", 0), 0u) << m.substr(0, 300);
  EXPECT_NE(m.find("characters left out"), std::string::npos) << m;
}

TEST(GraphValidation, ParameterTypesAndRanges) {
  TempDir dir;
  const std::string file = dir.file("p.yaml", R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
    params:
      frames: many
      fps: 5000
      width: 12.5
      colour: red
)");
  GraphRun r = run_graph(file, {}, false, false);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has(r.diagnostics, 7, "'frames' must be an integer, got 'many'"))
      << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 8, "'fps' must be in [1, 1000], got 5000")) << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 9, "'width' must be an integer")) << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 10, "unknown parameter 'colour'")) << dump(r.diagnostics);
  // Columns point at the value, not the key.
  for (const auto& x : r.diagnostics) {
    if (x.line == 8) {
      EXPECT_EQ(x.column, 12) << x.str();
    }
  }
}

TEST(GraphValidation, CyclesAreFound) {
  TempDir dir;
  const std::string file = dir.file("c.yaml", R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
  - id: a
    plugin: test_nodes
    node: fast_node
    inputs: { frames: b/seen }
  - id: b
    plugin: test_nodes
    node: fast_node
    inputs: { frames: a/seen }
)");
  GraphRun r = run_graph(file, {}, false, false);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has(r.diagnostics, 0, "cycle through nodes: a, b")) << dump(r.diagnostics);
}

TEST(GraphValidation, SchemaVersionAndMissingKeys) {
  TempDir dir;
  GraphRun r = run_graph(dir.file("v.yaml", "trailscope: 2\nnodes: []\n"), {}, false, false);
  EXPECT_TRUE(has(r.diagnostics, 1, "schema version 2 is not supported")) << dump(r.diagnostics);
  r = run_graph(dir.file("m.yaml", "seed: 1\n"), {}, false, false);
  EXPECT_TRUE(has(r.diagnostics, 0, "missing key 'trailscope'")) << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 0, "missing key 'nodes'")) << dump(r.diagnostics);
  r = run_graph(dir.file("s.yaml", "trailscope: 1\nnodes: [ {id: a\n"), {}, false, false);
  EXPECT_TRUE(has(r.diagnostics, 0, "YAML syntax error")) << dump(r.diagnostics);
}

TEST(GraphValidation, SetOverridesAreCheckedAndApplied) {
  TempDir dir;
  const std::string file = dir.file("g.yaml", R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
    params: { frames: 5 }
  - id: fast
    plugin: test_nodes
    node: fast_node
    inputs: { frames: src/frames }
)");
  host::GraphOverrides ov;
  ov.sets = {"src.frames=7", "src.fps=oops", "nobody.x=1", "src.unknown=2", "garbage"};
  GraphRun r = run_graph(file, ov, false, false);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has(r.diagnostics, 0, "--set src.fps=oops: must be a number")) << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 0, "no node 'nobody'")) << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 0, "has no parameter 'unknown'")) << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 0, "expected node.param=value")) << dump(r.diagnostics);
  ov.sets = {"src.frames=7"};
  r = run_graph(file, ov, false, true);
  ASSERT_TRUE(r.valid) << dump(r.diagnostics);
  ASSERT_TRUE(r.configured) << r.configure_error;
  EXPECT_EQ(r.result.frames, 7);
  EXPECT_EQ(stats(r.result, "fast")->calls, 7);
}

TEST(GraphValidation, VariablesMustBeSetAndAreSubstituted) {
  TempDir dir;
  const std::string file = dir.file("v.yaml", R"(trailscope: 1
camera: ${camera}
nodes:
  - id: src
    plugin: source_video
    params: { path: "${input}/x" }
)");
  GraphRun r = run_graph(file, {}, false, false);
  EXPECT_TRUE(has(r.diagnostics, 2, "variable ${camera} is not set (pass --camera"))
      << dump(r.diagnostics);
  EXPECT_TRUE(has(r.diagnostics, 6, "variable ${input} is not set (pass --input"))
      << dump(r.diagnostics);
  r = run_graph(dir.file("u.yaml",
                         "trailscope: 1\nnodes:\n  - id: s\n    plugin: source_video\n    params: "
                         "{ path: \"${nope}\" }\n"),
                {}, false, false);
  EXPECT_TRUE(has(r.diagnostics, 5, "unknown variable ${nope}")) << dump(r.diagnostics);
}

}  // namespace
