// The plugin's own test, with the SDK's node harness (README, "Testing a plugin"): the built .so is
// loaded as the host loads it, configured from YAML and fed frames; one case each for a bad
// parameter, the exact output, the optional input present and absent, an error Status and finish().
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <opencv2/imgproc.hpp>
#include <string>

using trailscope::testing::NodeHarness;

namespace {

// An 80x60 frame (one pixel a grid cell), grey 10 with a bright band of columns [x, x + 20).
std::shared_ptr<trailscope::Frame> FrameWithBand(int64_t seq, int x) {
  auto frame = NodeHarness::Make<trailscope::Frame>(seq, 1000 * seq);
  frame->grey = cv::Mat(60, 80, CV_8U, cv::Scalar(10));
  frame->grey.colRange(x, x + 20).setTo(250);
  cv::cvtColor(frame->grey, frame->bgr, cv::COLOR_GRAY2BGR);
  return frame;
}

TEST(BrightestColumn, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const trailscope::Status st = h.Configure("band_fraction: 0");
  EXPECT_NE(st.message().find("parameter 'band_fraction' must be in [0.01, 1]"), std::string::npos)
      << st.message();
}

TEST(BrightestColumn, FindsTheBrightBandWithoutTheOptionalInput) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("band_fraction: 0.25").ok());
  ASSERT_TRUE(h.Push("frames", FrameWithBand(3, 40)).ok());  // no obstacle mask pushed
  auto trail = h.EmittedAs<trailscope::TrailEstimate>("trail");
  ASSERT_EQ(trail.size(), 1u);
  EXPECT_TRUE(trail[0]->valid);
  EXPECT_EQ(trail[0]->bbox, cv::Rect2d(40, 30, 20, 30));
  EXPECT_EQ(trail[0]->seq, 3);  // the frame's, stamped by emit
  EXPECT_EQ(trail[0]->t_ns, 3000);
}

TEST(BrightestColumn, AnObstacleOverTheBandMovesTheHypothesisOff) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("band_fraction: 0.25").ok());
  auto mask = NodeHarness::Make<trailscope::ObstacleMask>(0, 0);
  mask->detector = cv::Mat::zeros(60, 80, CV_8U);
  mask->detector(cv::Rect(50, 40, 2, 2)).setTo(255);  // an obstacle in the bright band
  ASSERT_TRUE(h.Push("obstacles", mask).ok());
  auto frame = FrameWithBand(1, 40);
  frame->grey.colRange(0, 20).setTo(200);  // a dimmer band elsewhere
  cv::cvtColor(frame->grey, frame->bgr, cv::COLOR_GRAY2BGR);
  ASSERT_TRUE(h.Push("frames", frame).ok());
  auto trail = h.EmittedAs<trailscope::TrailEstimate>("trail");
  ASSERT_EQ(trail.size(), 1u);
  EXPECT_EQ(trail[0]->bbox, cv::Rect2d(0, 30, 20, 30));  // the dimmer band, clear of the obstacle
}

TEST(BrightestColumn, AFrameSmallerThanTheGridIsAnErrorNamingIt) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure().ok());
  auto frame = NodeHarness::Make<trailscope::Frame>(7, 0);
  frame->grey = cv::Mat(30, 40, CV_8U, cv::Scalar(10));
  cv::cvtColor(frame->grey, frame->bgr, cv::COLOR_GRAY2BGR);
  const trailscope::Status st = h.Push("frames", frame);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("frame 7 is 40x30, smaller than the detector grid"),
            std::string::npos)
      << st.message();
  EXPECT_TRUE(h.emitted().empty());
}

TEST(BrightestColumn, FinishReportsTheFramesWithABand) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure().ok());
  ASSERT_TRUE(h.Push("frames", FrameWithBand(0, 10)).ok());
  ASSERT_TRUE(h.Push("frames", FrameWithBand(1, 30)).ok());
  ASSERT_TRUE(h.Finish().ok());
  ASSERT_FALSE(h.logs().empty());
  EXPECT_EQ(h.logs().back().message, "a band on 2 of 2 frames");
}

}  // namespace
