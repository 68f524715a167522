// The example's own test, with the SDK's node harness (README, "Testing a plugin"): the built .so
// is loaded as the host loads it and fed frames of a small camera, and the keyframe's depth is
// checked against the flat ground worked out by hand.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <cmath>
#include <memory>
#include <string>

using trailscope::testing::NodeHarness;

namespace {

// 160x120, f = 100 px, principal point at the image centre (79.5, 59.5).
std::shared_ptr<trailscope::Frame> MakeFrame(int64_t seq) {
  auto camera = std::make_shared<trailscope::CameraModel>();
  camera->width = 160, camera->height = 120;
  camera->fx = camera->fy = 100, camera->cx = 79.5, camera->cy = 59.5;
  auto frame = NodeHarness::Make<trailscope::Frame>(seq, 1000 * seq);
  frame->grey = cv::Mat(camera->height, camera->width, CV_8U, cv::Scalar(128));
  frame->bgr = cv::Mat(camera->height, camera->width, CV_8UC3, cv::Scalar(128, 128, 128));
  frame->camera = camera;
  return frame;
}

TEST(FlatGroundDepth, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const trailscope::Status st = h.Configure("camera_height_m: 0");
  EXPECT_NE(st.message().find("parameter 'camera_height_m' must be in [0.01, 1000]"),
            std::string::npos)
      << st.message();
}

// Level camera 2 m up: row v sees the ground at depth 2 / ((v - 59.5) / 100), so idepth =
// (v - 59.5) / 200; max_depth_m 30 leaves rows with idepth < 1/30 (v <= 66) without depth.
TEST(FlatGroundDepth, KeyframeHoldsTheFlatGroundsInverseDepthBelowTheHorizon) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("{ camera_height_m: 2, pitch_deg: 0, max_depth_m: 30 }").ok());
  const auto frame = MakeFrame(4);
  ASSERT_TRUE(h.Push("frames", frame).ok());
  auto keyframes = h.EmittedAs<trailscope::Keyframe>("keyframes");
  ASSERT_EQ(keyframes.size(), 1u);
  const trailscope::Keyframe& kf = *keyframes[0];
  EXPECT_EQ(kf.seq, 4);  // stamped by emit from the frame
  EXPECT_EQ(kf.id, 0);
  EXPECT_TRUE(kf.final);
  ASSERT_EQ(kf.idepth.size(), cv::Size(160, 120));
  EXPECT_FLOAT_EQ(kf.idepth.at<float>(109, 3), 49.5f / 200);
  EXPECT_FLOAT_EQ(kf.idepth.at<float>(67, 150), 7.5f / 200);
  EXPECT_TRUE(std::isnan(kf.idepth.at<float>(66, 0)));  // beyond 30 m
  EXPECT_TRUE(std::isnan(kf.idepth.at<float>(10, 0)));  // above the horizon
  EXPECT_EQ(kf.points(), (120 - 67) * 160);
  EXPECT_EQ(kf.camera, frame->camera);  // the frame's own intrinsics
}

// Pitched down 30 degrees, 2 m up: the optical axis meets the ground 2 / sin 30° = 4 m ahead.
TEST(FlatGroundDepth, APitchedCameraSeesTheGroundAtTheCentreAtHeightOverSinPitch) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("{ camera_height_m: 2, pitch_deg: 30 }").ok());
  auto frame = MakeFrame(0);
  auto camera = std::make_shared<trailscope::CameraModel>(*frame->camera);
  camera->cy = 60;  // the optical axis through row 60
  frame->camera = camera;
  ASSERT_TRUE(h.Push("frames", frame).ok());
  auto keyframes = h.EmittedAs<trailscope::Keyframe>("keyframes");
  ASSERT_EQ(keyframes.size(), 1u);
  EXPECT_NEAR(keyframes[0]->idepth.at<float>(60, 80), 1.0 / 4.0, 1e-6);
}

// A pose on every frame (tracking lost, with the reason), a keyframe on every keyframe_every-th.
TEST(FlatGroundDepth, APoseOnEveryFrameAndAKeyframeEveryNth) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("keyframe_every: 2").ok());
  for (int64_t seq = 0; seq < 4; ++seq) ASSERT_TRUE(h.Push("frames", MakeFrame(seq)).ok());
  auto poses = h.EmittedAs<trailscope::CameraPose>("poses");
  ASSERT_EQ(poses.size(), 4u);
  for (int64_t seq = 0; seq < 4; ++seq) {
    EXPECT_EQ(poses[seq]->seq, seq);
    EXPECT_EQ(poses[seq]->tracking, trailscope::TrackingState::kLost);
    EXPECT_FALSE(poses[seq]->reason.empty());
    EXPECT_EQ(poses[seq]->keyframe, seq % 2 == 0);
  }
  auto keyframes = h.EmittedAs<trailscope::Keyframe>("keyframes");
  ASSERT_EQ(keyframes.size(), 2u);
  EXPECT_EQ(keyframes[0]->seq, 0);
  EXPECT_EQ(keyframes[1]->seq, 2);
  EXPECT_EQ(keyframes[1]->id, 1);
}

// A frame without a camera is an error naming the frame, not an empty keyframe.
TEST(FlatGroundDepth, AFrameWithoutACameraIsAnError) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure().ok());
  auto frame = MakeFrame(7);
  frame->camera.reset();
  const trailscope::Status st = h.Push("frames", frame);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("frame 7 has no camera"), std::string::npos) << st.message();
}

}  // namespace
