// libtrailscope_flight_scorer.so through the node harness: its parameters, where it writes
// without a path, and the exact flight.json and flight.jsonl of a two-frame flight. Its only input
// is its trigger (no optional inputs).
#include <gtest/gtest.h>
#include <stdlib.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace trailscope {
namespace {

namespace fs = std::filesystem;
using testing::NodeHarness;

struct TempDir {
  TempDir() {
    std::string t = (fs::temp_directory_path() / "flight_scorer_XXXXXX").string();
    path = mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::shared_ptr<FlightState> State(int64_t seq, double distance_m, const std::string& end) {
  auto f = NodeHarness::Make<FlightState>(seq, seq * 50000000);
  f->t_s = seq * 0.05;
  f->distance_m = distance_m, f->offset_m = 0.25, f->clearance_m = 1.5;
  f->forward_mps = 2, f->yaw_rate_rps = -0.125;
  f->mean_offset_m = 0.2, f->length_m = 20, f->commands = seq;
  f->end_reason = end;
  return f;
}

TEST(FlightScorerNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("world_seed: -2");
  EXPECT_NE(st.message().find("parameter 'world_seed' must be in [-1, "), std::string::npos)
      << st.message();
}

TEST(FlightScorerNode, WithoutAPathItNeedsAnOutputFolder) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  EXPECT_EQ(h.Configure().message(), "configure failed: flight_scorer: no 'path' and no --output");
  TempDir dir;
  auto out = NodeHarness::FromPlugin(PLUGIN_FILE);
  out.SetVariable("output", dir.path.string());
  ASSERT_TRUE(out.Configure().ok());
  ASSERT_TRUE(out.Finish().ok());
  EXPECT_TRUE(fs::exists(dir.path / "flight.json"));
}

TEST(FlightScorerNode, ATwoFrameFlightIsScoredExactly) {
  TempDir dir;
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("path: " + (dir.path / "f.json").string() +
                          "\nscenario: curved\nworld_seed: 3\nconfig: paper.yaml")
                  .ok());
  ASSERT_TRUE(h.Push("gt_flight", State(0, 0.0, "")).ok());
  ASSERT_TRUE(h.Push("gt_flight", State(1, 0.1, "end_of_world")).ok());
  ASSERT_TRUE(h.Finish().ok());
  EXPECT_TRUE(h.emitted().empty());  // it writes files, no packets
  EXPECT_EQ(ReadFile(dir.path / "f.json"),
            "{\n  \"distance_m\": 0.1000,\n  \"end_reason\": \"end_of_world\",\n  \"time_s\": "
            "0.0500,\n  \"mean_offset_m\": 0.2000,\n  \"length_m\": 20.0000,\n  \"reached_end\": "
            "true,\n  \"frames\": 2,\n  \"commands\": 1,\n  \"skipped\": 0,\n  "
            "\"mean_latency_ms\": 0.0000,\n  \"scenario\": \"curved\",\n  \"world_seed\": 3,\n  "
            "\"config\": \"paper.yaml\"\n}\n");
  const std::string lines = ReadFile(dir.path / "f.jsonl");
  EXPECT_EQ(
      lines.substr(0, lines.find('\n')),
      "{\"seq\":0,\"t_s\":0.0000,\"x\":0.0000,\"y\":0.0000,\"z\":0.0000,\"yaw\":0.0000,"
      "\"forward_mps\":2.0000,\"lateral_mps\":0.0000,\"yaw_rate_rps\":-0.1250,"
      "\"distance_m\":0.0000,\"offset_m\":0.2500,\"clearance_m\":1.5000,\"end_reason\":null}");
}

}  // namespace
}  // namespace trailscope
