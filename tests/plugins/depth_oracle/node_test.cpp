// libtrailscope_depth_oracle.so through the node harness, on ground truth from its gt_* ports (the
// closed-loop wiring; the folder reading is tested with whole graphs): its parameters, what it
// needs, the exact inputs of the trigger's frame, and an exact keyframe.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <string>

namespace trailscope {
namespace {

using testing::NodeHarness;

constexpr int64_t kMs = 1000000;  // ns

std::shared_ptr<Frame> MakeFrame(int64_t seq) {
  auto f = NodeHarness::Make<Frame>(seq, seq * 40 * kMs);
  f->bgr = cv::Mat(24, 32, CV_8UC3, cv::Scalar(60, 90, 70));
  f->grey = cv::Mat(24, 32, CV_8U, cv::Scalar(80));
  // The frame's camera, as every source gives it: the keyframe carries it (a keyframe without one
  // is refused by --check-packets, which the harness applies).
  auto camera = std::make_shared<CameraModel>();
  camera->width = 32, camera->height = 24, camera->fx = camera->fy = 30, camera->cx = 15.5,
  camera->cy = 11.5;
  f->camera = camera;
  return f;
}

std::shared_ptr<CameraPose> Pose(int64_t seq) {
  auto p = NodeHarness::Make<CameraPose>(seq, seq * 40 * kMs);
  p->T_world_cam = Sim3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5 * seq, 0, 0), 1.0);
  return p;
}

// A wall 2 m ahead everywhere.
std::shared_ptr<DepthImage> Depth(int64_t seq) {
  auto d = NodeHarness::Make<DepthImage>(seq, seq * 40 * kMs);
  d->depth_m = cv::Mat(24, 32, CV_32F, cv::Scalar(2.0f));
  return d;
}

TEST(DepthOracleNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("keyframe_every: 0");
  EXPECT_NE(st.message().find("parameter 'keyframe_every' must be in [1, 100000], got 0"),
            std::string::npos)
      << st.message();
}

TEST(DepthOracleNode, WithoutAGroundTruthFolderOrPortsItSaysWhatItNeeds) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  EXPECT_NE(h.Configure().message().find("depth_oracle reads ground truth and needs its folder"),
            std::string::npos);
}

TEST(DepthOracleNode, FromPortsEachFrameNeedsItsOwnPoseAndDepth) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("from_ports: true").ok());
  ASSERT_TRUE(h.Push("gt_poses", Pose(0)).ok());
  EXPECT_EQ(h.Push("frames", MakeFrame(0)).message(),
            "frame 0: from_ports needs gt_poses and gt_depth connected and present for every "
            "frame");
  ASSERT_TRUE(h.Push("gt_depth", Depth(0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  EXPECT_FALSE(h.Push("frames", MakeFrame(1)).ok());  // exact: frame 0's ground truth is not 1's
}

TEST(DepthOracleNode, AKeyframeCarriesTheTrueInverseDepthAndPose) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("from_ports: true\nkeyframe_every: 2").ok());
  for (int64_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(h.Push("gt_poses", Pose(k)).ok());
    ASSERT_TRUE(h.Push("gt_depth", Depth(k)).ok());
    ASSERT_TRUE(h.Push("frames", MakeFrame(k)).ok());
  }
  auto poses = h.EmittedAs<CameraPose>("poses");
  auto kfs = h.EmittedAs<Keyframe>("keyframes");
  ASSERT_EQ(poses.size(), 3u);  // a pose every frame
  ASSERT_EQ(kfs.size(), 2u);    // frames 0 and 2
  EXPECT_EQ(kfs[1]->seq, 2);
  EXPECT_TRUE(kfs[1]->final);
  EXPECT_EQ(kfs[1]->revision, 0);
  EXPECT_EQ(kfs[1]->density, DepthDensity::kDense);
  ASSERT_EQ(kfs[1]->idepth.size(), cv::Size(32, 24));
  EXPECT_EQ(cv::countNonZero(kfs[1]->idepth != 0.5f), 0);  // 1 / 2 m at every pixel
  EXPECT_EQ(kfs[1]->T_world_cam.t, Eigen::Vector3d(1.0, 0, 0));
  EXPECT_EQ(poses[1]->T_world_cam.t, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_EQ(poses[1]->tracking, TrackingState::kOk);
  EXPECT_FALSE(poses[1]->keyframe);
  EXPECT_TRUE(poses[2]->keyframe);
}

}  // namespace
}  // namespace trailscope
