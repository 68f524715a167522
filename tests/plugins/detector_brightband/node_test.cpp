// libtrailscope_detector_brightband.so through the node harness: its parameters, a frame it
// cannot use, and one exact estimate. Its only input is its trigger (no optional inputs).
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <string>

namespace trailscope {
namespace {

using testing::NodeHarness;

TEST(DetectorBrightbandNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("band_width: 2");
  EXPECT_NE(st.message().find("parameter 'band_width' must be in [0.01, 1], got 2"),
            std::string::npos)
      << st.message();
}

TEST(DetectorBrightbandNode, AFrameWithoutAGreyImageIsAnErrorOfThatFrame) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure().ok());
  const Status st = h.Push("frames", NodeHarness::Make<Frame>(3, 100));
  EXPECT_EQ(st.message(), "frame without a grey image");
  EXPECT_TRUE(h.emitted().empty());
}

TEST(DetectorBrightbandNode, TheBrightestQuarterOfTheLowerHalfIsTheTrail) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  ASSERT_TRUE(h.Configure().ok());
  auto f = NodeHarness::Make<Frame>(7, 233000000);
  f->grey = cv::Mat(120, 160, CV_8U, cv::Scalar(50));
  f->grey.colRange(20, 60).setTo(200);  // exactly one band of 40 columns (a quarter) is brightest
  ASSERT_TRUE(h.Push("frames", f).ok());
  auto t = h.EmittedAs<TrailEstimate>("trail");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0]->seq, 7);
  EXPECT_EQ(t[0]->t_ns, 233000000);
  EXPECT_TRUE(t[0]->valid);
  EXPECT_EQ(t[0]->bbox, cv::Rect2d(20, 60, 40, 60));  // columns [20, 60), rows [60, 120)
  EXPECT_EQ(t[0]->centroid, cv::Point2d(39.5, 89.5));
  EXPECT_EQ(t[0]->area_px, 2400);
  EXPECT_EQ(t[0]->image_size, cv::Size(160, 120));
  ASSERT_EQ(t[0]->field.size(), cv::Size(80, 60));
  EXPECT_DOUBLE_EQ(cv::sum(t[0]->field)[0], 600);  // 20 x 30 cells, each wholly in the band
  EXPECT_EQ(t[0]->field.at<float>(45, 10), 1.0f);
  EXPECT_EQ(t[0]->field.at<float>(45, 30), 0.0f);
}

}  // namespace
}  // namespace trailscope
