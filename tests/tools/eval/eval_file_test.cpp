// Eval-file validation: every problem reported with file:line:column.
#include "trailscope/eval/eval_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

class EvalFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(TRAILSCOPE_BINARY_DIR) / "test_tmp" / "eval_file_test";
    fs::create_directories(dir_);
    std::ofstream(dir_ / "graph.yaml") << "trailscope: 1\nnodes: []\n";
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  static bool Has(const std::vector<std::string>& errors, const std::string& needle) {
    for (const auto& e : errors)
      if (e.find(needle) != std::string::npos) return true;
    return false;
  }
  static std::string Join(const std::vector<std::string>& errors) {
    std::string s;
    for (const auto& e : errors) s += e + "\n";
    return s;
  }
  fs::path dir_;
};

TEST_F(EvalFileTest, ReadsAValidFile) {
  const std::string p =
      Write("ok.yaml",
            "trailscope_eval: 1\n"
            "sequences:\n"
            "  - { scenario: straight, seed: 3, frames: 40, size: 320x240 }\n"
            "  - { name: real, path: ., configs: [two_d] }\n"
            "configs:\n"
            "  - { name: two_d, path: graph.yaml, set: { detector.gamma: 0.3 } }\n"
            "  - { name: other, path: graph.yaml }\n"
            "seeds: [1, 2]\n"
            "keyframe_mode: run\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  ASSERT_TRUE(LoadEvalFile(p, &spec, &errors)) << Join(errors);
  ASSERT_EQ(spec.sequences.size(), 2u);
  EXPECT_EQ(spec.sequences[0].kind, EvalSequence::Kind::kRender);
  EXPECT_EQ(spec.sequences[0].name, "straight");
  EXPECT_EQ(spec.sequences[0].seed, 3);
  EXPECT_EQ(spec.sequences[0].frames, 40);
  EXPECT_EQ(spec.sequences[0].width, 320);
  EXPECT_EQ(spec.sequences[0].height, 240);
  EXPECT_EQ(spec.sequences[1].kind, EvalSequence::Kind::kFolder);
  EXPECT_EQ(fs::path(spec.sequences[1].path), fs::path(dir_).lexically_normal());
  EXPECT_EQ(spec.sequences[1].configs, std::vector<std::string>{"two_d"});
  ASSERT_EQ(spec.configs.size(), 2u);
  EXPECT_EQ(fs::path(spec.configs[0].path), (dir_ / "graph.yaml").lexically_normal());
  EXPECT_EQ(spec.configs[0].set, std::vector<std::string>{"detector.gamma=0.3"});
  EXPECT_EQ(spec.seeds, (std::vector<int>{1, 2}));
  EXPECT_EQ(spec.keyframe_mode, KeyframeMode::kRun);
}

// plugin_paths: folders relative to the eval file, every one of which must exist.
TEST_F(EvalFileTest, PluginPathsAreResolvedAgainstTheFileAndMustExist) {
  fs::create_directories(dir_ / "my_plugins");
  const std::string ok = Write("plugins.yaml",
                               "trailscope_eval: 1\n"
                               "sequences: [ { scenario: straight } ]\n"
                               "configs: [ { name: a, path: graph.yaml } ]\n"
                               "plugin_paths: [ my_plugins, /tmp ]\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  ASSERT_TRUE(LoadEvalFile(ok, &spec, &errors)) << Join(errors);
  EXPECT_EQ(spec.plugin_paths,
            (std::vector<std::string>{(dir_ / "my_plugins").lexically_normal().string(), "/tmp"}));

  const std::string bad = Write("plugins_bad.yaml",
                                "trailscope_eval: 1\n"
                                "sequences: [ { scenario: straight } ]\n"
                                "configs: [ { name: a, path: graph.yaml } ]\n"
                                "plugin_paths: [ my_plugins, no_such_folder ]\n");
  errors.clear();
  EXPECT_FALSE(LoadEvalFile(bad, &spec, &errors));
  EXPECT_TRUE(Has(errors, bad + ":4:29: error: plugin folder not found: ")) << Join(errors);
  EXPECT_TRUE(Has(errors, "no_such_folder")) << Join(errors);
  errors.clear();
  EXPECT_FALSE(LoadEvalFile(Write("plugins_map.yaml",
                                  "trailscope_eval: 1\n"
                                  "sequences: [ { scenario: straight } ]\n"
                                  "configs: [ { name: a, path: graph.yaml } ]\n"
                                  "plugin_paths: { a: b }\n"),
                            &spec, &errors));
  EXPECT_TRUE(Has(errors, "'plugin_paths' must be a list of strings")) << Join(errors);
}

TEST_F(EvalFileTest, UnknownKeyIsReportedWithItsPosition) {
  const std::string p = Write("unknown.yaml",
                              "trailscope_eval: 1\n"
                              "sequences:\n"
                              "  - scenario: straight\n"
                              "    framez: 40\n"
                              "configs:\n"
                              "  - { name: a, path: graph.yaml }\n"
                              "seedz: [1]\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  EXPECT_FALSE(LoadEvalFile(p, &spec, &errors));
  EXPECT_TRUE(Has(errors, p + ":4:5: error: unknown key 'framez' in a sequence")) << Join(errors);
  EXPECT_TRUE(Has(errors, p + ":7:1: error: unknown key 'seedz' in the eval file")) << Join(errors);
}

TEST_F(EvalFileTest, MissingConfigFileIsReportedAtItsPath) {
  const std::string p = Write("missing.yaml",
                              "trailscope_eval: 1\n"
                              "sequences: [ { scenario: straight } ]\n"
                              "configs:\n"
                              "  - name: a\n"
                              "    path: no_such_graph.yaml\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  EXPECT_FALSE(LoadEvalFile(p, &spec, &errors));
  EXPECT_TRUE(Has(errors, p + ":5:11: error: config file not found: ")) << Join(errors);
  EXPECT_TRUE(Has(errors, "no_such_graph.yaml")) << Join(errors);
}

TEST_F(EvalFileTest, ReportsEveryProblemAtOnce) {
  const std::string p = Write("many.yaml",
                              "trailscope_eval: 1\n"
                              "sequences:\n"
                              "  - { scenario: swamp }\n"
                              "  - { photo: nope.jpg }\n"
                              "  - { scenario: straight, path: . }\n"
                              "  - { scenario: dark, size: 320by240, configs: [zzz] }\n"
                              "configs:\n"
                              "  - { name: a, path: graph.yaml }\n"
                              "  - { name: a, path: graph.yaml, set: { gamma: 1 } }\n"
                              "seeds: [1, 1]\n"
                              "keyframe_mode: sometimes\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  EXPECT_FALSE(LoadEvalFile(p, &spec, &errors));
  EXPECT_TRUE(Has(errors, ":3:17: error: unknown trailsim scenario 'swamp'")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":4:5: error: a photo sequence needs 'mask'")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":5:5: error: a sequence needs exactly one of")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":6:29: error: 'size' must be WxH")) << Join(errors);
  EXPECT_TRUE(Has(errors, "unknown config 'zzz'")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":9:13: error: duplicate config name 'a'")) << Join(errors);
  EXPECT_TRUE(Has(errors, "'set' key 'gamma' must be NODE.PARAM")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":10:12: error: duplicate seed 1")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":11:16: error: 'keyframe_mode' must be every_n or run")) << Join(errors);
}

TEST_F(EvalFileTest, BaselinesAreConfigsReportedBesideTheFixedRegion) {
  const std::string p =
      Write("baselines.yaml",
            "trailscope_eval: 1\n"
            "sequences: [ { scenario: litter, frames: 40 }, { scenario: wander } ]\n"
            "configs: [ { name: paper, path: graph.yaml } ]\n"
            "baselines:\n"
            "  - { name: brightest_band, path: graph.yaml, set: { d.top: 0.6 } }\n"
            "first_scored_frame: 50\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  ASSERT_TRUE(LoadEvalFile(p, &spec, &errors)) << Join(errors);
  ASSERT_EQ(spec.configs.size(), 2u);  // configs first, then baselines
  EXPECT_EQ(spec.configs[0].name, "paper");
  EXPECT_FALSE(spec.configs[0].baseline);
  EXPECT_EQ(spec.configs[1].name, "brightest_band");
  EXPECT_TRUE(spec.configs[1].baseline);
  EXPECT_EQ(spec.configs[1].set, std::vector<std::string>{"d.top=0.6"});
  EXPECT_EQ(spec.first_scored_frame, 50);
  EXPECT_EQ(spec.sequences[0].scenario, "litter");
  EXPECT_EQ(spec.sequences[1].scenario, "wander");
}

TEST_F(EvalFileTest, BaselineProblemsAreReportedWithTheirPosition) {
  const std::string p = Write("bad_baselines.yaml",
                              "trailscope_eval: 1\n"
                              "sequences: [ { scenario: straight, configs: [band] } ]\n"
                              "configs: [ { name: band, path: graph.yaml } ]\n"
                              "baselines:\n"
                              "  - { name: band, path: graph.yaml }\n"
                              "  - { name: other, path: no_such_baseline.yaml, colour: grey }\n"
                              "first_scored_frame: -3\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  EXPECT_FALSE(LoadEvalFile(p, &spec, &errors));
  EXPECT_TRUE(Has(errors, ":5:13: error: duplicate baseline name 'band' (configs and baselines"))
      << Join(errors);
  EXPECT_TRUE(Has(errors, ":6:49: error: unknown key 'colour' in a baseline")) << Join(errors);
  EXPECT_TRUE(Has(errors, "error: baseline file not found: ")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":7:21: error: 'first_scored_frame' must be an integer")) << Join(errors);
  errors.clear();
  const std::string q = Write("listed_baseline.yaml",
                              "trailscope_eval: 1\n"
                              "sequences: [ { scenario: straight, configs: [band] } ]\n"
                              "configs: [ { name: a, path: graph.yaml } ]\n"
                              "baselines: [ { name: band, path: graph.yaml } ]\n");
  EXPECT_FALSE(LoadEvalFile(q, &spec, &errors));
  EXPECT_TRUE(Has(errors, ":2:46: error: 'band' is a baseline: baselines run on every sequence"))
      << Join(errors);
  errors.clear();
  const std::string r = Write("baselines_map.yaml",
                              "trailscope_eval: 1\n"
                              "sequences: [ { scenario: straight } ]\n"
                              "configs: [ { name: a, path: graph.yaml } ]\n"
                              "baselines: { name: band, path: graph.yaml }\n");
  EXPECT_FALSE(LoadEvalFile(r, &spec, &errors));
  EXPECT_TRUE(Has(errors, ":4:12: error: 'baselines' must be a list")) << Join(errors);
}

TEST_F(EvalFileTest, SyntaxErrorAndMissingFile) {
  EvalSpec spec;
  std::vector<std::string> errors;
  EXPECT_FALSE(LoadEvalFile((dir_ / "absent.yaml").string(), &spec, &errors));
  EXPECT_TRUE(Has(errors, "absent.yaml: error: cannot read the eval file")) << Join(errors);
  errors.clear();
  const std::string p = Write("syntax.yaml", "trailscope_eval: 1\nsequences: [ { a: 1 \n");
  EXPECT_FALSE(LoadEvalFile(p, &spec, &errors));
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors[0].rfind(p + ":", 0), 0u) << Join(errors);
}

TEST_F(EvalFileTest, OptionalPhotoMayBeAbsent) {
  const std::string p = Write("optional.yaml",
                              "trailscope_eval: 1\n"
                              "sequences:\n"
                              "  - { photo: nope.jpg, mask: nope.png, optional: true }\n"
                              "configs: [ { name: a, path: graph.yaml } ]\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  EXPECT_TRUE(LoadEvalFile(p, &spec, &errors)) << Join(errors);
  ASSERT_EQ(spec.sequences.size(), 1u);
  EXPECT_EQ(spec.sequences[0].name, "nope");
  EXPECT_TRUE(spec.sequences[0].optional);
  errors.clear();
  const std::string q = Write("required.yaml",
                              "trailscope_eval: 1\n"
                              "sequences:\n"
                              "  - { photo: nope.jpg, mask: nope.png }\n"
                              "configs: [ { name: a, path: graph.yaml } ]\n");
  EXPECT_FALSE(LoadEvalFile(q, &spec, &errors));
  EXPECT_TRUE(Has(errors, ":3:14: error: photo not found")) << Join(errors);
}

// Closed-loop entries (issue 21 item 7): `flights:` of `fly: { scenario, seed, length_m }`; an
// evaluation of flights only needs no sequences.
TEST_F(EvalFileTest, FlightsAreReadAndNeedNoSequences) {
  const std::string p = Write("flights.yaml",
                              "trailscope_eval: 1\n"
                              "flights:\n"
                              "  - fly: { scenario: curved, seed: 3, length_m: 100 }\n"
                              "  - { fly: { scenario: wander, seed: 1, length_m: 20.5, size: "
                              "160x120 }, name: short, configs: [other] }\n"
                              "configs:\n"
                              "  - { name: two_d, path: graph.yaml }\n"
                              "baselines:\n"
                              "  - { name: other, path: graph.yaml }\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  ASSERT_TRUE(LoadEvalFile(p, &spec, &errors)) << Join(errors);
  EXPECT_TRUE(spec.sequences.empty());
  ASSERT_EQ(spec.flights.size(), 2u);
  EXPECT_EQ(spec.flights[0].name, "curved-3");
  EXPECT_EQ(spec.flights[0].scenario, "curved");
  EXPECT_EQ(spec.flights[0].seed, 3);
  EXPECT_DOUBLE_EQ(spec.flights[0].length_m, 100);
  EXPECT_EQ(spec.flights[0].width, 320);
  EXPECT_EQ(spec.flights[0].height, 240);
  EXPECT_TRUE(spec.flights[0].configs.empty());
  EXPECT_EQ(spec.flights[1].name, "short");
  EXPECT_DOUBLE_EQ(spec.flights[1].length_m, 20.5);
  EXPECT_EQ(spec.flights[1].width, 160);
  EXPECT_EQ(spec.flights[1].configs, std::vector<std::string>{"other"});
}

TEST_F(EvalFileTest, FlightProblemsAreReportedWithTheirPosition) {
  const std::string p = Write("bad_flights.yaml",
                              "trailscope_eval: 1\n"
                              "flights:\n"
                              "  - fly: { scenario: marsh, seed: 1, length_m: 100 }\n"
                              "  - fly: { scenario: curved, seed: 1 }\n"
                              "  - fly: { scenario: curved, seed: 2, length_m: -5, speed: 3 }\n"
                              "  - { fly: { scenario: curved, seed: 1, length_m: 9 }, configs: "
                              "[nope] }\n"
                              "  - { scenario: curved }\n"
                              "configs:\n"
                              "  - { name: two_d, path: graph.yaml }\n");
  EvalSpec spec;
  std::vector<std::string> errors;
  EXPECT_FALSE(LoadEvalFile(p, &spec, &errors));
  EXPECT_TRUE(Has(errors, ":3:22: error: unknown trailsim scenario 'marsh'")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":4:10: error: 'fly:' needs scenario, seed and length_m"))
      << Join(errors);
  EXPECT_TRUE(Has(errors, "'length_m' must be a number of metres")) << Join(errors);
  EXPECT_TRUE(Has(errors, "unknown key 'speed' in fly:")) << Join(errors);
  EXPECT_TRUE(Has(errors, "unknown config 'nope'")) << Join(errors);
  EXPECT_TRUE(Has(errors, "duplicate flight name 'curved-1'")) << Join(errors);
  EXPECT_TRUE(Has(errors, ":7:5: error: a flight is a map with 'fly:")) << Join(errors);
  // Without flights, sequences are still needed.
  const std::string none = Write("none.yaml",
                                 "trailscope_eval: 1\n"
                                 "configs:\n"
                                 "  - { name: two_d, path: graph.yaml }\n");
  errors.clear();
  EXPECT_FALSE(LoadEvalFile(none, &spec, &errors));
  EXPECT_TRUE(Has(errors, "'sequences' must be a non-empty list")) << Join(errors);
}

}  // namespace
}  // namespace trailscope::eval
