// Back edges (issue 21 item 2): a loop closed through an input declared back_edge: true gets the
// producer's packet of the previous frame in replay (none on frame 0) and its latest in realtime;
// graph validation exempts it from the cycle check and refuses what makes no sense.
#include <gtest/gtest.h>

#include "graph_test_util.h"

using namespace trailscope;
using namespace trailscope::testing;

namespace {

bool Has(const std::vector<host::Diagnostic>& d, int line, const std::string& text) {
  for (const auto& x : d)
    if ((line == 0 || x.line == line) && x.message.find(text) != std::string::npos) return true;
  return false;
}

std::string Dump(const std::vector<host::Diagnostic>& d) {
  std::string s;
  for (const auto& x : d) s += x.str() + "\n";
  return s;
}

// feedback_source -> a -> b, and b's output back to the source.
const char* kLoop = R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: feedback_source
    params: { frames: 30, fps: 100 }
    inputs: { echo: { from: b/seen, back_edge: true } }
  - id: a
    plugin: test_nodes
    node: fast_node
    inputs: { frames: src/frames }
  - id: b
    plugin: test_nodes
    node: fast_node
    inputs: { frames: a/seen }
)";

}  // namespace

TEST(BackEdge, ReplayDeliversThePreviousFramesPacket) {
  TempDir dir;
  // feedback_source fails the run if frame k does not get b's packet of frame k - 1.
  GraphRun r = run_graph(dir.file("loop.yaml", kLoop), {});
  ASSERT_TRUE(r.valid) << Dump(r.diagnostics);
  ASSERT_TRUE(r.configured) << r.configure_error;
  EXPECT_TRUE(r.result.ok) << r.result.error;
  EXPECT_EQ(r.result.frames, 30);
  EXPECT_EQ(stats(r.result, "b")->calls, 30);
}

TEST(BackEdge, ReplayWithoutThePacketOfThePreviousFrameGivesNone) {
  TempDir dir;
  // b runs only on every other frame (a thrower that fails, skipped, on odd frames): the source
  // gets nothing for the frames after those, and says so when it expects an echo.
  std::string g = kLoop;
  g.replace(g.find("node: fast_node\n    inputs: { frames: src/frames }"),
            std::string("node: fast_node\n    inputs: { frames: src/frames }").size(),
            "node: thrower\n    params: { when: process_status }\n    on_error: skip\n"
            "    inputs: { frames: src/frames }");
  g.replace(g.find("frames: a/seen"), std::string("frames: a/seen").size(), "frames: a/frames_out");
  GraphRun r = run_graph(dir.file("gaps.yaml", g), {});
  ASSERT_TRUE(r.valid) << Dump(r.diagnostics);
  ASSERT_TRUE(r.configured) << r.configure_error;
  EXPECT_FALSE(r.result.ok);
  EXPECT_NE(r.result.error.find("frame 2 got no echo"), std::string::npos) << r.result.error;
}

TEST(BackEdge, RealtimeDeliversTheLatestPacket) {
  TempDir dir;
  GraphRun r = run_graph(dir.file("loop.yaml", kLoop), {}, true);
  ASSERT_TRUE(r.configured) << r.configure_error;
  EXPECT_TRUE(r.result.ok) << r.result.error;
  EXPECT_EQ(r.result.frames, 30);
}

TEST(BackEdge, ValidationExemptsItFromTheCycleCheckAndRefusesMisuse) {
  TempDir dir;
  // The same loop without back_edge is a cycle (and a source's input must be a back edge).
  std::string cyc = kLoop;
  cyc.replace(cyc.find("{ from: b/seen, back_edge: true }"),
              std::string("{ from: b/seen, back_edge: true }").size(), "b/seen");
  GraphRun r = run_graph(dir.file("cycle.yaml", cyc), {}, false, false);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(Has(r.diagnostics, 7, "is a source: its input 'echo' must be a back edge"))
      << Dump(r.diagnostics);
  EXPECT_TRUE(Has(r.diagnostics, 0, "cycle through nodes: src, a, b")) << Dump(r.diagnostics);
  // Between two ordinary nodes: the back edge breaks the cycle; without it, a cycle.
  std::string two = R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
  - id: a
    plugin: test_nodes
    node: joiner
    inputs: { frames: src/frames, seen: { from: b/seen, back_edge: true } }
  - id: b
    plugin: test_nodes
    node: fast_node
    inputs: { frames: a/joined }
)";
  r = run_graph(dir.file("two.yaml", two), {}, false, false);
  EXPECT_TRUE(r.valid) << Dump(r.diagnostics);
  two.replace(two.find("{ from: b/seen, back_edge: true }"),
              std::string("{ from: b/seen, back_edge: true }").size(), "b/seen");
  r = run_graph(dir.file("two_cycle.yaml", two), {}, false, false);
  EXPECT_TRUE(Has(r.diagnostics, 0, "cycle through nodes: a, b")) << Dump(r.diagnostics);
  // Keys that make no sense on a back edge, a trigger as a back edge, a bad value.
  const char* bad = R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: feedback_source
    inputs: { echo: { from: a/seen, back_edge: true, sync: latest_before } }
  - id: a
    plugin: test_nodes
    node: fast_node
    inputs: { frames: { from: src/frames, back_edge: true } }
  - id: b
    plugin: test_nodes
    node: fast_node
    inputs: { frames: { from: src/frames, back_edge: maybe } }
)";
  r = run_graph(dir.file("bad.yaml", bad), {}, false, false);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(Has(r.diagnostics, 6, "'sync' does not apply to a back edge")) << Dump(r.diagnostics);
  EXPECT_TRUE(Has(r.diagnostics, 10, "is the node's trigger and cannot be a back edge"))
      << Dump(r.diagnostics);
  EXPECT_TRUE(Has(r.diagnostics, 14, "'back_edge' must be true or false")) << Dump(r.diagnostics);
}
