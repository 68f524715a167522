#include "trailscope/eval/depth_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace trailscope::eval {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Ground truth [1 2 4 5 NaN 3] m; a monocular estimate at half scale (idepth = 2/d) whose third
// pixel is 10% too far, plus an estimate without ground truth and a non-positive one.
void Fixture(cv::Mat* idepth, cv::Mat* gt) {
  *gt = (cv::Mat_<float>(1, 6) << 1, 2, 4, 5, kNaN, 3);
  *idepth = (cv::Mat_<float>(1, 6) << 2.0f, 1.0f, 2.0f / 4.4f, kNaN, 1.0f, 0.0f);
}

TEST(DepthErrorTest, MedianScaleAlignment) {
  cv::Mat idepth, gt;
  Fixture(&idepth, &gt);
  const DepthErrorResult r = ComputeDepthError(idepth, gt);
  ASSERT_TRUE(r.valid) << r.reason;
  EXPECT_EQ(r.pixels, 6);
  EXPECT_EQ(r.estimated_pixels, 4);
  EXPECT_EQ(r.ground_truth_pixels, 5);
  EXPECT_EQ(r.compared_pixels, 3);
  EXPECT_DOUBLE_EQ(r.coverage, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.gt_coverage, 5.0 / 6.0);
  EXPECT_NEAR(r.scale, 2.0, 1e-6);                  // median of d_gt·idepth = {2, 2, 1.82}
  EXPECT_NEAR(r.median_relative_error, 0.0, 1e-6);  // {0, 0, 0.1}
  EXPECT_NEAR(r.mean_relative_error, 0.1 / 3.0, 1e-6);
  EXPECT_NEAR(r.median_inverse_depth_error, 0.0, 1e-6);
}

TEST(DepthErrorTest, WithoutAlignment) {
  cv::Mat idepth, gt;
  Fixture(&idepth, &gt);
  DepthErrorOptions o;
  o.median_scale_alignment = false;
  const DepthErrorResult r = ComputeDepthError(idepth, gt, o);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.scale, 1.0);
  // d_est = {0.5, 1, 2.2}: relative errors {0.5, 0.5, 0.45}.
  EXPECT_NEAR(r.median_relative_error, 0.5, 1e-6);
  EXPECT_NEAR(r.mean_relative_error, 1.45 / 3.0, 1e-6);
  // |1/d_est − 1/d_gt| = {1, 0.5, 0.2045}.
  EXPECT_NEAR(r.median_inverse_depth_error, 0.5, 1e-6);
}

TEST(DepthErrorTest, RangeLimitsAndNothingToCompare) {
  cv::Mat idepth, gt;
  Fixture(&idepth, &gt);
  DepthErrorOptions o;
  o.max_gt_depth = 1.5;  // only the 1 m pixel remains
  const DepthErrorResult r = ComputeDepthError(idepth, gt, o);
  EXPECT_EQ(r.compared_pixels, 1);
  const cv::Mat none(1, 6, CV_32F, cv::Scalar(kNaN));
  const DepthErrorResult empty = ComputeDepthError(none, gt);
  EXPECT_FALSE(empty.valid);
  EXPECT_EQ(empty.coverage, 0.0);
  EXPECT_FALSE(empty.reason.empty());
  EXPECT_THROW(ComputeDepthError(cv::Mat(1, 5, CV_32F), gt), std::invalid_argument);
  EXPECT_THROW(ComputeDepthError(cv::Mat(1, 6, CV_8U), gt), std::invalid_argument);
  o.min_gt_depth = 2.0;
  EXPECT_FALSE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace trailscope::eval
