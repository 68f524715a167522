#include "trailscope/eval/principal_axis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(PrincipalAxisTest, RectangleHasExactAspectRatio) {
  cv::Mat m(50, 60, CV_8UC1, cv::Scalar(0));
  m(cv::Rect(10, 20, 10, 2)).setTo(255);  // 10 wide, 2 tall: horizontal
  const PrincipalAxis a = ComputePrincipalAxis(m);
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.pixel_count, 20);
  EXPECT_NEAR(a.axis_ratio, 5.0, 1e-9);
  EXPECT_NEAR(a.direction_rad, kPi / 2, 1e-9);  // horizontal: +π/2 (range is (−π/2, π/2])
  EXPECT_NEAR(a.centroid_u, 14.5, 1e-9);
  EXPECT_NEAR(a.centroid_v, 20.5, 1e-9);
  EXPECT_NEAR(a.major_std, 10.0 / std::sqrt(12.0), 1e-9);

  cv::Mat vertical(50, 60, CV_8UC1, cv::Scalar(0));
  vertical(cv::Rect(5, 3, 3, 12)).setTo(1);
  const PrincipalAxis b = ComputePrincipalAxis(vertical);
  EXPECT_NEAR(b.axis_ratio, 4.0, 1e-9);
  EXPECT_NEAR(b.direction_rad, 0.0, 1e-9);
}

TEST(PrincipalAxisTest, DiagonalsFollowTheConventionsAngle) {
  cv::Mat down_right(40, 40, CV_8UC1, cv::Scalar(0));  // (0,0)→(39,39): top-left to bottom-right
  cv::Mat up_right(40, 40, CV_8UC1, cv::Scalar(0));    // bottom-left to top-right
  for (int i = 0; i < 40; ++i) {
    down_right.at<uchar>(i, i) = 255;
    up_right.at<uchar>(39 - i, i) = 255;
  }
  EXPECT_NEAR(ComputePrincipalAxis(down_right).direction_rad, -kPi / 4, 1e-9);
  EXPECT_NEAR(ComputePrincipalAxis(up_right).direction_rad, kPi / 4, 1e-9);
  EXPECT_GT(ComputePrincipalAxis(up_right).axis_ratio, 10.0);
}

TEST(PrincipalAxisTest, EmptyAndSinglePixel) {
  cv::Mat m(10, 10, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE(ComputePrincipalAxis(m).valid);
  m.at<uchar>(3, 4) = 1;
  const PrincipalAxis a = ComputePrincipalAxis(m);
  EXPECT_TRUE(a.valid);
  EXPECT_NEAR(a.axis_ratio, 1.0, 1e-12);  // a unit square is isotropic
  EXPECT_THROW(ComputePrincipalAxis(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(ComputePrincipalAxis(cv::Mat(3, 3, CV_32F)), std::invalid_argument);
}

TEST(PrincipalAxisTest, AngleHelpers) {
  EXPECT_NEAR(WrapAxisAngle(-kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAxisAngle(3 * kPi / 4), -kPi / 4, 1e-12);
  EXPECT_NEAR(WrapAxisAngle(0.3 + 5 * kPi), 0.3, 1e-9);
  const double deg = kPi / 180;
  EXPECT_NEAR(AxisAngleDifference(80 * deg, -80 * deg), 20 * deg, 1e-12);
  EXPECT_NEAR(AxisAngleDifference(10 * deg, 40 * deg), 30 * deg, 1e-12);
  EXPECT_NEAR(AxisAngleDifference(0, kPi / 2), kPi / 2, 1e-12);
}

}  // namespace
}  // namespace trailscope::eval
