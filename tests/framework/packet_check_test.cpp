// The invariants of --check-packets (host/packet_check.h), one broken at a time on an otherwise
// good packet, each with its exact message; then the same check in a run, where it stops the run
// naming the node, and in the node harness.
#include <gtest/gtest.h>
#include <trailscope/host/packet_check.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>

#include "graph_test_util.h"

namespace trailscope::host {
namespace {

std::shared_ptr<CameraModel> Camera(int w, int h) {
  auto c = std::make_shared<CameraModel>();
  c->width = w, c->height = h, c->fx = c->fy = 100, c->cx = w / 2.0, c->cy = h / 2.0;
  return c;
}

std::shared_ptr<Keyframe> GoodKeyframe(int64_t id, int revision) {
  auto k = std::make_shared<Keyframe>();
  k->seq = 3, k->id = id, k->revision = revision;
  k->camera = Camera(32, 24);
  k->idepth = cv::Mat(24, 32, CV_32F, cv::Scalar(0.5));
  k->idepth_var = cv::Mat(24, 32, CV_32F, cv::Scalar(0.01));
  k->grey = cv::Mat(24, 32, CV_8U, cv::Scalar(9));
  return k;
}

TEST(PacketCheck, AGoodKeyframePassesAndEachBrokenFieldIsNamed) {
  PacketChecker c;
  EXPECT_EQ(c.Check(*GoodKeyframe(0, 0)), "");

  auto k = GoodKeyframe(1, 0);
  k->camera.reset();
  EXPECT_EQ(c.Check(*k), "camera is null (ground_ransac back-projects idepth with it)");
  k = GoodKeyframe(1, 0);
  k->idepth = cv::Mat(12, 16, CV_32F, cv::Scalar(0.5));
  EXPECT_EQ(c.Check(*k), "idepth is 16x12 but its camera is 32x24 (they must match)");
  k = GoodKeyframe(1, 0);
  k->idepth.release();
  EXPECT_EQ(c.Check(*k), "idepth is empty");
  k = GoodKeyframe(1, 0);
  k->idepth = cv::Mat(24, 32, CV_64F, cv::Scalar(0.5));
  EXPECT_EQ(c.Check(*k), "idepth is OpenCV type 6, not CV_32FC1");
  k = GoodKeyframe(1, 0);
  k->idepth_var = cv::Mat(12, 16, CV_32F, cv::Scalar(0.5));
  EXPECT_EQ(c.Check(*k), "idepth_var is 16x12 but idepth is 32x24");
  k = GoodKeyframe(1, 0);
  k->T_world_cam.s = 0;
  EXPECT_EQ(c.Check(*k), "T_world_cam.s must be > 0, got 0.000000");
  k = GoodKeyframe(-1, 0);
  EXPECT_EQ(c.Check(*k), "id is -1 (must be >= 0)");
  k = GoodKeyframe(1, 0);
  k->seq = -1;
  EXPECT_EQ(c.Check(*k),
            "seq is -1 (a packet names the frame it describes; emit from process() stamps the "
            "trigger's)");
}

TEST(PacketCheck, KeyframeRevisionsOnlyGrowAndNoneFollowsTheFinal) {
  PacketChecker c;
  EXPECT_EQ(c.Check(*GoodKeyframe(5, 0)), "");
  EXPECT_EQ(c.Check(*GoodKeyframe(5, 2)), "");
  EXPECT_EQ(c.Check(*GoodKeyframe(5, 1)),
            "keyframe 5 revision 1 comes after revision 2 (revisions only grow)");
  auto last = GoodKeyframe(5, 3);
  last->final = true;
  EXPECT_EQ(c.Check(*last), "");
  EXPECT_EQ(c.Check(*GoodKeyframe(5, 4)), "keyframe 5 revision 4 comes after its final revision 3");
  EXPECT_EQ(c.Check(*GoodKeyframe(6, 0)), "");  // another keyframe is not held to keyframe 5's
  PacketChecker other;                          // another node's keyframe 5 neither
  EXPECT_EQ(other.Check(*GoodKeyframe(5, 0)), "");
}

TEST(PacketCheck, GroundObstaclesTrailAndFrameInvariants) {
  PacketChecker c;
  GroundEstimate g;
  g.seq = 0;
  EXPECT_EQ(c.Check(g), "valid is false but reason is empty (say why there is no plane)");
  g.reason = "too few points";
  EXPECT_EQ(c.Check(g), "");
  g.valid = true, g.plane.n = Eigen::Vector3d(0, -2, 0), g.plane.d = 1;
  EXPECT_EQ(c.Check(g), "plane.n is not a unit normal (norm 2.000000)");
  g.plane.n = Eigen::Vector3d(0, -1, 0);
  EXPECT_EQ(c.Check(g), "");

  ObstacleMask m;
  m.seq = 4, m.data_seq = 2;
  m.detector = cv::Mat::zeros(48, 64, CV_8U);
  EXPECT_EQ(c.Check(m), "detector is 64x48, not the detector grid 80x60");
  m.detector = cv::Mat::zeros(60, 80, CV_8U);
  EXPECT_EQ(c.Check(m), "");
  m.data_seq = 5;
  EXPECT_EQ(c.Check(m), "data_seq 5 is after the packet's frame 4 (an age below 0)");

  TrailEstimate t;
  t.seq = 1, t.valid = true;
  t.region = cv::Mat::zeros(60, 80, CV_8U);
  EXPECT_EQ(c.Check(t),
            "image_size is 0x0 in a valid estimate (centroid and bbox are in its pixels)");
  t.image_size = {320, 240};
  EXPECT_EQ(c.Check(t), "");
  t.obstacles_data_seq = 1;  // the frame's own keyframe
  EXPECT_EQ(c.Check(t), "");
  t.obstacles_data_seq = 2;
  EXPECT_EQ(
      c.Check(t),
      "obstacles_data_seq is 2, not -1 (no mask) or a seq in [0, 1] (a mask from the future)");
  t.obstacles_data_seq = -1;
  t.centroid.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.Check(t), "centroid or bbox is not finite in a valid estimate");

  Frame f;
  f.seq = 0;
  f.bgr = cv::Mat::zeros(24, 32, CV_8UC3);
  f.grey = cv::Mat::zeros(24, 32, CV_8U);
  EXPECT_EQ(c.Check(f), "");  // no camera: a 2-D graph needs none
  f.camera = Camera(64, 48);
  EXPECT_EQ(c.Check(f),
            "camera is 64x48 but the image is 32x24 (the camera of the image as emitted)");

  PointCloud cloud;
  cloud.seq = 0;
  cloud.points.resize(3);
  cloud.labels.resize(2);
  EXPECT_EQ(c.Check(cloud), "2 labels for 3 points");

  Validation v;  // no rule: no consumer relies on its numbers' ranges
  v.seq = 0, v.confidence = 1.5;
  EXPECT_EQ(c.Check(v), "");
}

TEST(PacketCheck, TheMessageNamesNodePortPacketAndFrame) {
  Keyframe k;
  k.seq = 12;
  EXPECT_EQ(PacketCheckMessage("depth", "depth_lsd", "keyframes", k, "camera is null"),
            "--check-packets: node 'depth' (depth_lsd) emitted on 'keyframes' a "
            "trailscope.Keyframe/1 for frame 12 that its consumers cannot use: camera is null");
}

// A run with the check on stops at the first broken packet, naming node, port, packet, frame and
// invariant; without it (the default outside the tests) the same graph runs to its end.
TEST(PacketCheck, ARunStopsAtTheFirstBrokenPacketNamingTheNode) {
  trailscope::testing::TempDir dir;
  const std::string file =
      dir.file("g.yaml",
               "trailscope: 1\n"
               "plugin_paths: [ " +
                   std::string(TEST_PLUGIN_DIR) +
                   " ]\n"
                   "nodes:\n"
                   "  - { id: video, plugin: test_nodes, node: synthetic_source, params: { "
                   "frames: 8 } }\n"
                   "  - { id: depth, plugin: test_nodes, node: cameraless_keyframes, params: "
                   "{ break_at: 5 }, inputs: { frames: video/frames } }\n");
  auto run = [&](bool check) {
    PluginRegistry reg({});
    register_builtins(&reg);
    ValidatedGraph g;
    std::vector<Diagnostic> diags;
    EXPECT_TRUE(load_graph(file, GraphOverrides{}, &reg, &g, &diags))
        << (diags.empty() ? "" : diags[0].str());
    RunOptions opt;
    opt.check_packets = check;
    Runner runner(std::move(g), opt);
    std::string error;
    EXPECT_TRUE(runner.configure(&error)) << error;
    return runner.run();
  };
  // The tests' CTestTestfile turns the check on for every run; this test sets it itself.
  const char* env = std::getenv("TRAILSCOPE_CHECK_PACKETS");
  const std::string saved = env ? env : "";
  unsetenv("TRAILSCOPE_CHECK_PACKETS");
  const RunResult checked = run(true);
  EXPECT_FALSE(checked.ok);
  EXPECT_EQ(checked.error,
            "--check-packets: node 'depth' (cameraless_keyframes) emitted on 'keyframes' a "
            "trailscope.Keyframe/1 for frame 5 that its consumers cannot use: camera is null "
            "(ground_ransac back-projects idepth with it)");
  EXPECT_LE(checked.frames, 6);  // stopped after frame 5's round
  const RunResult unchecked = run(false);
  EXPECT_TRUE(unchecked.ok) << unchecked.error;
  EXPECT_EQ(unchecked.frames, 8);
  setenv("TRAILSCOPE_CHECK_PACKETS", "1", 1);
  EXPECT_FALSE(run(false).ok);  // the environment switch alone turns it on
  if (env)
    setenv("TRAILSCOPE_CHECK_PACKETS", saved.c_str(), 1);
  else
    unsetenv("TRAILSCOPE_CHECK_PACKETS");
}

// The node harness checks every emitted packet the same way, unless told not to.
TEST(PacketCheck, TheNodeHarnessReportsABrokenPacketFromPush) {
  auto frame = trailscope::testing::NodeHarness::Make<Frame>(0, 0);
  frame->grey = cv::Mat(24, 32, CV_8U, cv::Scalar(1));
  frame->bgr = cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 1, 1));
  auto h = trailscope::testing::NodeHarness::FromPlugin(
      std::string(TEST_PLUGIN_DIR) + "/libtrailscope_test_nodes.so", "cameraless_keyframes");
  ASSERT_TRUE(h.Configure("break_at: 0").ok());
  const Status st = h.Push("frames", frame);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("node '"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("(cameraless_keyframes) emitted on 'keyframes' a "
                              "trailscope.Keyframe/1 for frame 0 that its consumers cannot use: "
                              "camera is null"),
            std::string::npos)
      << st.message();
  EXPECT_EQ(h.emitted().size(), 1u);  // still collected, to look at

  auto quiet = trailscope::testing::NodeHarness::FromPlugin(
      std::string(TEST_PLUGIN_DIR) + "/libtrailscope_test_nodes.so", "cameraless_keyframes");
  quiet.CheckPackets(false);
  ASSERT_TRUE(quiet.Configure("break_at: 0").ok());
  EXPECT_TRUE(quiet.Push("frames", frame).ok());
}

}  // namespace
}  // namespace trailscope::host
