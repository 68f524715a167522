// Issue 17 item 7: swapping the depth source of configs/paper.yaml means changing the depth node's
// plugin: line and its own params: block, nothing else. Checked two ways: the shipped sfm.yaml and
// oracle.yaml are paper.yaml with exactly that swap, and paper.yaml so swapped to each of
// depth_lsd, depth_sfm and depth_oracle validates and runs a short trailsim flight.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "integration_util.h"

namespace trailscope::integration {
namespace {

namespace fs = std::filesystem;

YAML::Node LoadConfig(const std::string& name) {
  return YAML::LoadFile((fs::path(TRAILSCOPE_SOURCE_DIR) / "configs" / name).string());
}

YAML::Node DepthNode(const YAML::Node& graph) {
  for (const auto& n : graph["nodes"])
    if (n["id"].as<std::string>() == "depth") return n;
  return YAML::Node();
}

// paper.yaml with the depth node's plugin and params replaced by those of `donor`'s depth node
// (no params in the donor: none in the result). A deep copy: paper stays as it is.
YAML::Node SwapDepthSource(const YAML::Node& paper, const YAML::Node& donor) {
  YAML::Node graph = YAML::Clone(paper);
  YAML::Node depth = DepthNode(graph);
  const YAML::Node from = DepthNode(donor);
  depth["plugin"] = from["plugin"].as<std::string>();
  if (from["params"])
    depth["params"] = YAML::Clone(from["params"]);
  else
    depth.remove("params");
  return graph;
}

// The same YAML document up to style and comments: the same keys in the same order, the same
// scalars.
bool SameYaml(const YAML::Node& a, const YAML::Node& b, std::string* where) {
  if (a.Type() != b.Type()) return *where += ": different kinds", false;
  if (a.IsScalar())
    return a.Scalar() == b.Scalar() || (*where += ": " + a.Scalar() + " vs " + b.Scalar(), false);
  if (a.size() != b.size()) return *where += ": different sizes", false;
  if (a.IsSequence()) {
    for (size_t i = 0; i < a.size(); ++i) {
      std::string w = *where + "[" + std::to_string(i) + "]";
      if (!SameYaml(a[i], b[i], &w)) return *where = w, false;
    }
    return true;
  }
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib) {
    std::string w = *where + "." + ia->first.Scalar();
    if (ia->first.Scalar() != ib->first.Scalar()) return *where = w + ": key order", false;
    if (!SameYaml(ia->second, ib->second, &w)) return *where = w, false;
  }
  return true;
}

TEST(DepthSwap, ShippedConfigsArePaperWithOnlyTheDepthPluginAndParamsChanged) {
  const YAML::Node paper = LoadConfig("paper.yaml");
  ASSERT_TRUE(DepthNode(paper)) << "paper.yaml has no node 'depth'";
  for (const char* name : {"sfm.yaml", "oracle.yaml"}) {
    const YAML::Node shipped = LoadConfig(name);
    std::string where = name;
    EXPECT_TRUE(SameYaml(SwapDepthSource(paper, shipped), shipped, &where)) << where;
  }
}

// A config that differs from paper.yaml elsewhere is caught (the check above can fail).
TEST(DepthSwap, ADifferenceOutsideTheDepthPluginAndParamsIsFound) {
  const YAML::Node paper = LoadConfig("paper.yaml");
  YAML::Node other = YAML::Clone(LoadConfig("sfm.yaml"));
  DepthNode(other)["inputs"]["frames"]["queue_size"] = 4;
  std::string where = "sfm";
  EXPECT_FALSE(SameYaml(SwapDepthSource(paper, other), other, &where));
  EXPECT_EQ(where, "sfm.nodes[1].inputs.frames.queue_size: 25 vs 4");
}

class DepthSwapRun : public ::testing::TestWithParam<const char*> {};

// paper.yaml swapped the documented way validates and runs 40 frames with each depth source:
// every frame reaches the depth node and the ground stage, and keyframes are made.
TEST_P(DepthSwapRun, PaperYamlRunsWithTheDepthSourceSwappedIn) {
  const std::string plugin = GetParam();
  const std::string donor = plugin == "depth_lsd"   ? "paper.yaml"
                            : plugin == "depth_sfm" ? "sfm.yaml"
                                                    : "oracle.yaml";
  const YAML::Node graph = SwapDepthSource(LoadConfig("paper.yaml"), LoadConfig(donor));
  ASSERT_EQ(DepthNode(graph)["plugin"].as<std::string>(), plugin);
  const fs::path file = RunDir("depth_swap_" + plugin + ".yaml");
  fs::create_directories(file.parent_path());
  std::ofstream(file) << YAML::Dump(graph) << "\n";

  constexpr int kFrames = 40;
  const std::string seq = CachedSequence("curved", 1, kFrames, 320, 240);
  ASSERT_FALSE(seq.empty());
  RunSpec s;
  s.config = file.string();  // absolute: RunConfig's source-dir prefix does not apply
  s.input = seq;
  s.output = RunDir("depth_swap_" + plugin);
  const RunReport r = RunConfig(s);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.result.frames, kFrames);
  EXPECT_GE(r.result.keyframes, 1);
  for (const auto& n : r.result.nodes) {
    if (n.id == "depth" || n.id == "ground") {
      EXPECT_EQ(n.calls, kFrames) << n.id;
    }
    EXPECT_EQ(n.errors, 0) << n.id;
  }
}

INSTANTIATE_TEST_SUITE_P(Sources, DepthSwapRun,
                         ::testing::Values("depth_lsd", "depth_sfm", "depth_oracle"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace trailscope::integration
