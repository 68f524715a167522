#include "trailscope/eval/baseline_region.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "shared_data.h"
#include "trailscope/eval/trail_success.h"

namespace trailscope::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(BaselineRegionTest, EllipseSitsOnTheBottomEdgeInsideTheImage) {
  const cv::Mat m = BaselineRegion(cv::Size(640, 480));
  ASSERT_EQ(m.size(), cv::Size(640, 480));
  const cv::Rect box = cv::boundingRect(m);
  // 1/4 of the width wide, 1/3 of the height tall, touching the bottom row, horizontally centred.
  EXPECT_EQ(box, cv::Rect(240, 320, 160, 160));
  // Bottom row: |u − 319.5| ≤ 80·sqrt(1 − (79.5/80)²) = 8.93 → columns 311..328.
  EXPECT_EQ(cv::countNonZero(m.row(479)), 18);
  EXPECT_EQ(cv::countNonZero(m.row(320)), 18);
  EXPECT_EQ(cv::countNonZero(m.row(319)), 0);
  // Area close to π·a·b = π·80·80.
  EXPECT_NEAR(cv::countNonZero(m), kPi * 80 * 80, 0.01 * kPi * 80 * 80);
  cv::Mat flipped;
  cv::flip(m, flipped, 1);
  EXPECT_EQ(cv::countNonZero(m != flipped), 0);  // symmetric about the vertical centre line
}

TEST(BaselineRegionTest, OddSizesAndOptions) {
  const cv::Mat m = BaselineRegion(cv::Size(81, 61));
  const cv::Rect box = cv::boundingRect(m);
  EXPECT_EQ(box.y + box.height, 61);     // reaches the bottom row
  EXPECT_EQ(box.x + box.width / 2, 40);  // centre column of an odd width
  EXPECT_THROW(BaselineRegion(cv::Size(0, 10)), std::invalid_argument);
  BaselineRegionOptions o;
  o.width_fraction = 0;
  EXPECT_FALSE(o.IsValid(nullptr));
  EXPECT_THROW(BaselineRegion(cv::Size(10, 10), o), std::invalid_argument);
}

TEST(BaselineRegionTest, ScoredByTheSameRule) {
  // A trail straight ahead, in the bottom-centre: the baseline hits it.
  cv::Mat straight(480, 640, CV_8UC1, cv::Scalar(0));
  straight.colRange(230, 410).setTo(255);
  EXPECT_TRUE(ScoreTrailFrame(BaselineRegion(straight.size()), straight).hit);
  // A trail on the left third: the baseline misses it.
  cv::Mat left(480, 640, CV_8UC1, cv::Scalar(0));
  left.colRange(0, 200).setTo(255);
  EXPECT_FALSE(ScoreTrailFrame(BaselineRegion(left.size()), left).hit);
}

TEST(BaselineRegionTest, RealTrailPhotos) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("trail_images");
  const auto dir = trailscope::testing::shared_data("trail_images");
  int scored = 0;
  for (const char* name : {"trail_0", "trail_1", "trail_8", "rot_c"}) {
    const cv::Mat gt =
        cv::imread((dir / (std::string(name) + "_trail.png")).string(), cv::IMREAD_GRAYSCALE);
    if (gt.empty()) continue;
    const TrailFrameScore s = ScoreTrailFrame(BaselineRegion(gt.size()), gt);
    // trail_8 is the data set's negative example (empty mask).
    EXPECT_EQ(s.negative, std::string(name) == "trail_8") << name;
    EXPECT_GT(s.hypothesis_pixels, 0) << name;
    ++scored;
  }
  EXPECT_GT(scored, 0);
}

}  // namespace
}  // namespace trailscope::eval
