// The command line: help everywhere, exit codes, validate output with positions, run, inspect.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <trailscope/plugin.h>

#include <array>
#include <cstdio>

#include "graph_test_util.h"

using namespace trailscope::testing;

namespace {

struct Out {
  int code;
  std::string text;
};

Out sh(const std::string& args) {
  const std::string cmd = std::string(TRAILSCOPE_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) text.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

TEST(Cli, HelpEverywhere) {
  for (const char* c :
       {"--help", "run --help", "validate --help", "plugins --help", "inspect --help"}) {
    Out o = sh(c);
    EXPECT_EQ(o.code, 0) << c;
    EXPECT_NE(o.text.find("usage: trailscope"), std::string::npos) << c << "\n" << o.text;
  }
}

TEST(Cli, UsageErrorsExitWithTwo) {
  EXPECT_EQ(sh("frobnicate").code, 2);
  EXPECT_EQ(sh("run").code, 2);
  EXPECT_EQ(sh("run x.yaml --seed -3").code, 2);
  EXPECT_EQ(sh("run x.yaml --bogus").code, 2);
}

TEST(Cli, ValidatePrintsEveryProblemWithPositions) {
  TempDir dir;
  const std::string f =
      dir.file("bad.yaml", "trailscope: 1\nsed: 3\nnodes:\n  - id: v\n    plugin: source_vidoe\n");
  Out o = sh("validate " + f);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.text.find(f + ":2:1: error: unknown top-level key 'sed'"), std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find(f + ":5:13: error: node 'v': unknown plugin 'source_vidoe'"),
            std::string::npos)
      << o.text;
  EXPECT_NE(o.text.find("2 problems found"), std::string::npos) << o.text;
}

// --check-packets on the command line: a depth node whose keyframes lose their camera at frame 2
// fails the run (exit 1) naming it; without the flag (and without the tests' environment switch)
// the same run succeeds.
TEST(Cli, CheckPacketsFailsARunOnAPacketItsConsumersCannotUse) {
  TempDir dir;
  const std::string g = dir.file("g.yaml", R"(trailscope: 1
plugin_paths: [ )" + std::string(TEST_PLUGIN_DIR) +
                                               R"( ]
nodes:
  - { id: src, plugin: test_nodes, node: synthetic_source, params: { frames: 5 } }
  - { id: depth, plugin: test_nodes, node: cameraless_keyframes, params: { break_at: 2 },
      inputs: { frames: src/frames } }
  - { id: out, plugin: sink_run, inputs: { frames: src/frames, keyframes: depth/keyframes } }
)");
  const std::string out = (dir.path() / "o").string();
  const std::string unset = "env -u TRAILSCOPE_CHECK_PACKETS " + std::string(TRAILSCOPE_EXE);
  auto run = [&](const std::string& flags) {
    const std::string cmd =
        unset + " run " + g + " --output " + out + " --quiet " + flags + " 2>&1";
    FILE* p = popen(cmd.c_str(), "r");
    std::string text;
    std::array<char, 4096> buf;
    while (size_t n = fread(buf.data(), 1, buf.size(), p)) text.append(buf.data(), n);
    const int status = pclose(p);
    return Out{WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
  };
  Out o = run("--check-packets");
  EXPECT_EQ(o.code, 1) << o.text;
  EXPECT_NE(o.text.find("--check-packets: node 'depth' (cameraless_keyframes) emitted on "
                        "'keyframes' a trailscope.Keyframe/1 for frame 2 that its consumers "
                        "cannot use: camera is null"),
            std::string::npos)
      << o.text;
  o = run("");
  EXPECT_EQ(o.code, 0) << o.text;
}

TEST(Cli, RunWritesOutputsAndSaysWhere) {
  TempDir dir;
  const std::string g = dir.file("g.yaml", R"(trailscope: 1
plugin_paths: [ )" + std::string(TEST_PLUGIN_DIR) +
                                               R"( ]
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
    params: { frames: 5 }
  - id: out
    plugin: sink_run
    inputs: { frames: src/frames }
)");
  const std::string out = (dir.path() / "o").string();
  Out o = sh("run " + g + " --output " + out);
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("outputs in " + out), std::string::npos) << o.text;
  for (const char* f :
       {"frames.jsonl", "trajectory.txt", "keyframes.jsonl", "summary.json", "overlay.mp4"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / f)) << f;
  EXPECT_EQ(sh("validate " + g).code, 0);
}

TEST(Cli, InspectAndPlugins) {
  Out o = sh("inspect sink_run");
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.text.find("save_masks  bool  default=false"), std::string::npos) << o.text;
  o = sh(std::string("inspect test_nodes --plugin-path ") + TEST_PLUGIN_DIR);
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("node class slow_node  [slow"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("\n  description: nodes for the framework tests\n  licence: MIT\n  ABI: " +
                        std::to_string(TRAILSCOPE_ABI_MAJOR) + "." +
                        std::to_string(TRAILSCOPE_ABI_MINOR) + "\n"),
            std::string::npos)
      << o.text;
  EXPECT_EQ(sh("inspect no_such_plugin").code, 1);
  o = sh(std::string("plugins --plugin-path ") + TEST_PLUGIN_DIR);
  EXPECT_EQ(o.code, 0);
  EXPECT_NE(o.text.find("test_nodes 1.2.3"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("    nodes for the framework tests  [licence MIT]\n"), std::string::npos)
      << o.text;
}

}  // namespace
