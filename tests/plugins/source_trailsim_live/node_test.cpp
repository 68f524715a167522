// libtrailscope_source_trailsim_live.so through the node harness: a source (Step), its parameters,
// the graph camera it must match, flying without commands, and the back edge that brings the
// controller's command of the previous frame.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <string>

namespace trailscope {
namespace {

using testing::NodeHarness;

// A short, small flight: 64x48 frames at 25 fps, no image effects.
const char* const kParams =
    "scenario: straight\nwidth: 64\nheight: 48\nlength_m: 5\neffects: false";

NodeHarness Source(const std::string& params = kParams) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure(params);
  EXPECT_TRUE(st.ok()) << st.message();
  return h;
}

std::shared_ptr<DroneCommand> Command(int64_t seq, double yaw_rate_rps) {
  auto c = NodeHarness::Make<DroneCommand>(seq, seq * 40000000);
  c->forward_mps = 1.0, c->yaw_rate_rps = yaw_rate_rps, c->mode = "trail";
  return c;
}

TEST(SourceTrailsimLiveNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("width: 8");
  EXPECT_NE(st.message().find("parameter 'width' must be in [16, 8192], got 8"), std::string::npos)
      << st.message();
}

TEST(SourceTrailsimLiveNode, AGraphCameraOfAnotherSizeIsRefused) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  auto cam = std::make_shared<CameraModel>();
  cam->width = 640, cam->height = 480, cam->fx = cam->fy = 500, cam->cx = 319.5, cam->cy = 239.5;
  cam->source = "cam.yaml";
  h.SetCamera(cam);
  EXPECT_EQ(h.Configure(kParams).message(),
            "configure failed: the graph's camera (cam.yaml) is 640x480 but source_trailsim_live "
            "renders 64x48");
}

TEST(SourceTrailsimLiveNode, WithoutCommandsItFliesOnAtItsSpeedAndStampsEachFrame) {
  auto h = Source();
  ASSERT_TRUE(h.Step().ok());
  ASSERT_TRUE(h.Step().ok());
  auto frames = h.EmittedAs<Frame>("frames");
  auto flight = h.EmittedAs<FlightState>("gt_flight");
  ASSERT_EQ(frames.size(), 2u);
  ASSERT_EQ(flight.size(), 2u);
  EXPECT_EQ(frames[1]->seq, 1);
  EXPECT_EQ(frames[1]->t_ns, 40000000);  // 1 / 25 s
  EXPECT_EQ(frames[1]->bgr.size(), cv::Size(64, 48));
  EXPECT_EQ(frames[1]->camera->width, 64);
  EXPECT_EQ(h.EmittedAs<DepthImage>("gt_depth")[1]->depth_m.size(), cv::Size(64, 48));
  EXPECT_EQ(flight[1]->commands, 0);
  EXPECT_EQ(flight[1]->yaw_rate_rps, 0);
  EXPECT_GT(flight[1]->distance_m, 0);
}

TEST(SourceTrailsimLiveNode, TheBackEdgeBringsThePreviousFramesCommandOnly) {
  auto h = Source();
  ASSERT_TRUE(h.Step().ok());                             // frame 0
  ASSERT_TRUE(h.Push("commands", Command(5, 0.5)).ok());  // not of frame 0: not taken
  ASSERT_TRUE(h.Step().ok());                             // frame 1
  EXPECT_EQ(h.EmittedAs<FlightState>("gt_flight")[1]->commands, 0);
  ASSERT_TRUE(h.Push("commands", Command(1, 0.5)).ok());  // the controller's answer to frame 1
  ASSERT_TRUE(h.Step().ok());                             // frame 2 flies on it
  auto flight = h.EmittedAs<FlightState>("gt_flight");
  ASSERT_EQ(flight.size(), 3u);
  EXPECT_EQ(flight[2]->commands, 1);
  EXPECT_GT(flight[2]->yaw_rate_rps, 0);  // turning left, as commanded
}

TEST(SourceTrailsimLiveNode, TheFlightEndsAtTheWorldsEnd) {
  auto h = Source("scenario: straight\nwidth: 16\nheight: 16\nlength_m: 0.5\neffects: false");
  Status st;
  int frames = 0;
  while ((st = h.Step()).ok() && frames < 1000) ++frames;
  EXPECT_TRUE(st.end_of_stream()) << st.message();
  EXPECT_EQ(h.EmittedAs<FlightState>("gt_flight").back()->end_reason, "end_of_world");
}

}  // namespace
}  // namespace trailscope
