#include "trailscope/eval/mask_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

TEST(MaskMetricsTest, KnownOverlap) {
  cv::Mat predicted(10, 10, CV_8UC1, cv::Scalar(0)), truth(10, 10, CV_8UC1, cv::Scalar(0));
  predicted.colRange(0, 6).setTo(255);  // 60 px
  truth.colRange(3, 10).setTo(1);       // 70 px; overlap columns 3..5 = 30 px
  const MaskScores s = CompareMasks(predicted, truth);
  EXPECT_EQ(s.true_positives, 30);
  EXPECT_EQ(s.false_positives, 30);
  EXPECT_EQ(s.false_negatives, 40);
  EXPECT_EQ(s.true_negatives, 0);
  EXPECT_DOUBLE_EQ(s.iou, 0.3);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall, 30.0 / 70.0);
}

TEST(MaskMetricsTest, IdenticalDisjointAndEmpty) {
  cv::Mat a(8, 8, CV_8UC1, cv::Scalar(0)), b(8, 8, CV_8UC1, cv::Scalar(0));
  a(cv::Rect(0, 0, 4, 4)).setTo(255);
  EXPECT_DOUBLE_EQ(CompareMasks(a, a).iou, 1.0);
  b(cv::Rect(4, 4, 4, 4)).setTo(255);
  EXPECT_DOUBLE_EQ(CompareMasks(a, b).iou, 0.0);
  const cv::Mat empty(8, 8, CV_8UC1, cv::Scalar(0));
  const MaskScores none = CompareMasks(empty, empty);
  EXPECT_TRUE(std::isnan(none.iou));
  EXPECT_TRUE(std::isnan(none.precision));
  EXPECT_TRUE(std::isnan(none.recall));
  EXPECT_EQ(none.true_negatives, 64);
  EXPECT_DOUBLE_EQ(CompareMasks(empty, a).recall, 0.0);
  EXPECT_THROW(CompareMasks(a, cv::Mat(4, 4, CV_8UC1)), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
