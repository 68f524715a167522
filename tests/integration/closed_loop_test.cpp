// Closed-loop flights (issue 21): `trailscope fly` on 20 m worlds, asserting the mechanics, not the
// distance: the controller's commands come back through the back edge on every frame, the flight
// ends as the stop conditions say (end of the world; leaving the trail; the time limit), replay is
// deterministic, depth_oracle works from the gt_* ports and no estimator may take them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace {

struct Out {
  int code;
  std::string text;
};

Out Sh(const std::string& args) {
  const std::string cmd = std::string(TRAILSCOPE_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  std::array<char, 4096> buf;
  while (size_t n = fread(buf.data(), 1, buf.size(), p)) text.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The number after "key": in flight.json.
double Number(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1e9;
  return std::stod(json.substr(at + key.size() + 3));
}

class ClosedLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("trailscope_fly_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  Out Fly(const std::string& config, const std::string& scenario, int seed, const std::string& out,
          const std::string& extra = "") {
    return Sh("fly " + std::string(TRAILSCOPE_SOURCE_DIR) + "/configs/" + config + " --scenario " +
              scenario + " --seed " + std::to_string(seed) +
              " --length 20 --size 160x120 --output " + (dir_ / out).string() + " --quiet " +
              extra);
  }
  fs::path dir_;
};

}  // namespace

TEST_F(ClosedLoop, TheDetectorFliesTheTrailOnItsOwnCommandsAndReplayRepeatsIt) {
  Out o = Fly("detector_2d.yaml", "curved", 1, "a");
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string f = Read(dir_ / "a" / "flight.json");
  EXPECT_NE(f.find("\"end_reason\": \"end_of_world\""), std::string::npos) << f;
  EXPECT_NEAR(Number(f, "distance_m"), 20.0, 1e-6);
  EXPECT_NEAR(Number(f, "time_s"), 10.0, 0.05);  // 2 m/s, one frame period a frame
  // Every frame after the first got the controller's command of the frame before (back edge).
  EXPECT_EQ(Number(f, "commands"), Number(f, "frames") - 1);
  for (const char* out : {"frames.jsonl", "overlay.mp4", "summary.json", "flight.jsonl",
                          "flight_graph.yaml", "camera.yaml"})
    EXPECT_TRUE(fs::exists(dir_ / "a" / out)) << out;
  // Replay is deterministic, loop and all.
  ASSERT_EQ(Fly("detector_2d.yaml", "curved", 1, "b").code, 0);
  EXPECT_EQ(Read(dir_ / "a" / "flight.jsonl"), Read(dir_ / "b" / "flight.jsonl"));
}

TEST_F(ClosedLoop, FlyingStraightLeavesACurvedTrailAndTheTimeLimitStopsAFlight) {
  // curved seed 2 bends off a straight line within 20 m (the baseline's flight).
  Out o = Fly("fly_straight.yaml", "curved", 2, "straight");
  ASSERT_EQ(o.code, 0) << o.text;
  std::string f = Read(dir_ / "straight" / "flight.json");
  EXPECT_NE(f.find("\"end_reason\": \"left_trail\""), std::string::npos) << f;
  EXPECT_LT(Number(f, "distance_m"), 19.0);
  o = Fly("fly_straight.yaml", "curved", 1, "timeout", "--set video.time_limit_s=2");
  ASSERT_EQ(o.code, 0) << o.text;
  f = Read(dir_ / "timeout" / "flight.json");
  EXPECT_NE(f.find("\"end_reason\": \"timeout\""), std::string::npos) << f;
  EXPECT_NEAR(Number(f, "time_s"), 2.04, 1e-6);
}

TEST_F(ClosedLoop, TheOracleTakesGroundTruthFromTheGtPortsAndNoEstimatorMay) {
  Out o = Fly("oracle.yaml", "straight", 1, "oracle");
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string f = Read(dir_ / "oracle" / "flight.json");
  EXPECT_NE(f.find("\"end_reason\": \"end_of_world\""), std::string::npos) << f;
  const std::string g = Read(dir_ / "oracle" / "flight_graph.yaml");
  EXPECT_NE(g.find("gt_depth: video/gt_depth"), std::string::npos) << g;
  // The same flight graph with the detector fed the source's true poses is refused.
  std::string bad = g;
  const std::string poses = "from: depth/poses, sync: latest_before";
  ASSERT_NE(bad.find(poses), std::string::npos) << g;
  bad.replace(bad.find(poses), poses.size(), "from: video/gt_poses, sync: latest_before");
  const fs::path bad_file = dir_ / "bad_graph.yaml";
  std::ofstream(bad_file) << bad;
  o = Sh("validate " + bad_file.string());
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("video/gt_poses is ground truth; only depth_oracle and flight_scorer may "
                        "take gt_* ports"),
            std::string::npos)
      << o.text;
}

TEST_F(ClosedLoop, SimulatedRealtimeDelaysCommandsByTheMeasuredLatencyAndSkipsFrames) {
  // Each command acts the detector's and controller's measured time after its frame; camera
  // frames while they work are skipped (how many depends on the machine's speed).
  Out o = Fly("detector_2d.yaml", "straight", 1, "rt", "--realtime");
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string f = Read(dir_ / "rt" / "flight.json");
  EXPECT_NE(f.find("\"end_reason\": \"end_of_world\""), std::string::npos) << f;
  EXPECT_GT(Number(f, "mean_latency_ms"), 0.0);
  // Simulated time still advances one period a camera frame, taken or skipped.
  EXPECT_NEAR(Number(f, "frames") + Number(f, "skipped"), Number(f, "time_s") * 25 + 1, 1e-6);
  EXPECT_NE(Read(dir_ / "rt" / "flight_graph.yaml").find("latency_nodes: \"control,detector\""),
            std::string::npos);
}
