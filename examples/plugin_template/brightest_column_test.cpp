// The plugin's own test, with the SDK's node harness (README, "Testing a plugin"): the built .so is
// loaded as the host loads it, configured from YAML and fed one frame.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <opencv2/imgproc.hpp>
#include <string>

using trailscope::testing::NodeHarness;

TEST(BrightestColumn, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const trailscope::Status st = h.Configure("band_fraction: 0");
  EXPECT_NE(st.message().find("parameter 'band_fraction' must be in [0.01, 1]"), std::string::npos)
      << st.message();
}

TEST(BrightestColumn, FindsTheBrightBand) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure("band_fraction: 0.25").ok());
  auto frame = NodeHarness::Make<trailscope::Frame>(3, 3000);
  frame->grey = cv::Mat(60, 80, CV_8U, cv::Scalar(10));
  frame->grey.colRange(40, 60).setTo(250);  // the 20-column band [40, 60)
  cv::cvtColor(frame->grey, frame->bgr, cv::COLOR_GRAY2BGR);
  ASSERT_TRUE(h.Push("frames", frame).ok());
  auto trail = h.EmittedAs<trailscope::TrailEstimate>("trail");
  ASSERT_EQ(trail.size(), 1u);
  EXPECT_EQ(trail[0]->bbox, cv::Rect2d(40, 30, 20, 30));
  EXPECT_EQ(trail[0]->seq, 3);  // the frame's, stamped by emit
  EXPECT_EQ(trail[0]->t_ns, 3000);
}
