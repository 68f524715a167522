#include "trailscope/eval/trail_success.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

// 100×100 frame (dilation radius round(0.02·100) = 2 px) with a vertical trail in columns 40..59.
cv::Mat VerticalTrail() {
  cv::Mat gt(100, 100, CV_8UC1, cv::Scalar(0));
  gt.colRange(40, 60).setTo(255);
  return gt;
}

// Columns [first, last] of rows 20..79.
cv::Mat Columns(int first, int last) {
  cv::Mat h(100, 100, CV_8UC1, cv::Scalar(0));
  h(cv::Range(20, 80), cv::Range(first, last + 1)).setTo(255);
  return h;
}

TEST(TrailSuccessTest, HalfInsideIsAMissEightyPercentIsAHit) {
  // Dilated trail: columns 38..61.
  const TrailFrameScore half = ScoreTrailFrame(Columns(52, 71), VerticalTrail());
  EXPECT_FALSE(half.negative);
  EXPECT_EQ(half.hypothesis_pixels, 20 * 60);
  EXPECT_EQ(half.inside_pixels, 10 * 60);  // columns 52..61
  EXPECT_DOUBLE_EQ(half.inside_fraction, 0.5);
  EXPECT_FALSE(half.hit);

  const TrailFrameScore eighty = ScoreTrailFrame(Columns(46, 65), VerticalTrail());
  EXPECT_EQ(eighty.inside_pixels, 16 * 60);  // columns 46..61
  EXPECT_DOUBLE_EQ(eighty.inside_fraction, 0.8);
  EXPECT_TRUE(eighty.hit);
}

TEST(TrailSuccessTest, SeventyPercentIsTheBoundary) {
  EXPECT_TRUE(ScoreTrailFrame(Columns(48, 67), VerticalTrail()).hit);   // 14/20 = 70%
  EXPECT_FALSE(ScoreTrailFrame(Columns(49, 68), VerticalTrail()).hit);  // 13/20 = 65%
}

TEST(TrailSuccessTest, DilationRadiusIsRoundedTwoPercentOfWidth) {
  const TrailSuccessOptions o;
  EXPECT_EQ(TrailDilationRadiusPx(640, o), 13);  // 12.8
  EXPECT_EQ(TrailDilationRadiusPx(100, o), 2);
  EXPECT_EQ(TrailDilationRadiusPx(125, o), 3);  // 2.5 rounds half away from zero
  EXPECT_EQ(TrailDilationRadiusPx(124, o), 2);  // 2.48
  EXPECT_EQ(TrailDilationRadiusPx(24, o), 0);   // 0.48: no dilation
  EXPECT_THROW(TrailDilationRadiusPx(0, o), std::invalid_argument);
}

TEST(TrailSuccessTest, DiscKernelIsEuclidean) {
  const cv::Mat k = DiscKernel(2);
  ASSERT_EQ(k.size(), cv::Size(5, 5));
  EXPECT_EQ(cv::countNonZero(k), 13);  // dx² + dy² ≤ 4
  EXPECT_EQ(k.at<uchar>(2, 0), 1);     // (−2, 0)
  EXPECT_EQ(k.at<uchar>(1, 1), 1);     // (−1, −1)
  EXPECT_EQ(k.at<uchar>(1, 0), 0);     // (−2, −1): 5 > 4
  EXPECT_EQ(cv::countNonZero(DiscKernel(0)), 1);
}

TEST(TrailSuccessTest, DilationEdgeCases) {
  // A single trail pixel in the corner: only the quarter disc inside the image, no wrap-around.
  cv::Mat gt(100, 100, CV_8UC1, cv::Scalar(0));
  gt.at<uchar>(0, 0) = 255;
  const cv::Mat d = DilateTrailMask(gt, {});
  EXPECT_EQ(cv::countNonZero(d), 6);  // (0,0) (1,0) (0,1) (1,1) (2,0) (0,2)
  EXPECT_EQ(d.at<uchar>(99, 99), 0);
  EXPECT_EQ(d.at<uchar>(0, 99), 0);
  // Any non-zero value counts as trail; the output is 255.
  cv::Mat ones(100, 100, CV_8UC1, cv::Scalar(0));
  ones.at<uchar>(50, 50) = 1;
  const cv::Mat d1 = DilateTrailMask(ones, {});
  EXPECT_EQ(cv::countNonZero(d1), 13);
  EXPECT_EQ(d1.at<uchar>(50, 52), 255);
  EXPECT_EQ(d1.at<uchar>(51, 52), 0);
  // Too narrow an image for any dilation.
  cv::Mat narrow(10, 24, CV_8UC1, cv::Scalar(0));
  narrow.at<uchar>(5, 5) = 255;
  EXPECT_EQ(cv::countNonZero(DilateTrailMask(narrow, {})), 1);
}

TEST(TrailSuccessTest, HypothesisBesideTheTrailWithinTheMarginIsAHit) {
  // Columns 60..61 are outside the trail but within the 2 px dilation.
  EXPECT_TRUE(ScoreTrailFrame(Columns(60, 61), VerticalTrail()).hit);
  const TrailFrameScore s = ScoreTrailFrame(Columns(60, 62), VerticalTrail());
  EXPECT_NEAR(s.inside_fraction, 2.0 / 3.0, 1e-12);
  EXPECT_FALSE(s.hit);
}

TEST(TrailSuccessTest, EmptyHypothesisIsAMiss) {
  const TrailFrameScore s =
      ScoreTrailFrame(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), VerticalTrail());
  EXPECT_TRUE(s.hypothesis_empty);
  EXPECT_FALSE(s.hit);
  EXPECT_FALSE(s.negative);
  EXPECT_FALSE(s.elongated);
  EXPECT_NE(s.reason.find("empty"), std::string::npos);
}

TEST(TrailSuccessTest, NegativeFrameIsFlaggedNotScored) {
  const cv::Mat no_trail(100, 100, CV_8UC1, cv::Scalar(0));
  const TrailFrameScore with_h = ScoreTrailFrame(Columns(10, 20), no_trail);
  EXPECT_TRUE(with_h.negative);
  EXPECT_TRUE(with_h.false_positive);
  EXPECT_FALSE(with_h.hit);
  const TrailFrameScore without =
      ScoreTrailFrame(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), no_trail);
  EXPECT_TRUE(without.negative);
  EXPECT_FALSE(without.false_positive);
}

// 200×200 frame, diagonal trail band |u − v| ≤ 6 (top-left to bottom-right: direction −45°).
cv::Mat DiagonalTrail() {
  cv::Mat gt(200, 200, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 200; ++v)
    for (int u = 0; u < 200; ++u)
      if (std::abs(u - v) <= 6) gt.at<uchar>(v, u) = 255;
  return gt;
}

// Diagonal strip |u − v − offset| ≤ 3 for u in [50, 150].
cv::Mat DiagonalStrip(int offset) {
  cv::Mat h(200, 200, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 200; ++v)
    for (int u = 50; u <= 150; ++u)
      if (std::abs(u - v - offset) <= 3) h.at<uchar>(v, u) = 255;
  return h;
}

TEST(TrailSuccessTest, AlignedOnADiagonalBand) {
  const TrailFrameScore s = ScoreTrailFrame(DiagonalStrip(0), DiagonalTrail());
  EXPECT_TRUE(s.hit);
  EXPECT_TRUE(s.elongated);
  EXPECT_TRUE(s.aligned);
  // The strip's vertical end cuts tilt its moments slightly off −45°.
  EXPECT_NEAR(s.hypothesis_direction_rad, -kPi / 4, 0.01);
  EXPECT_NEAR(s.trail_direction_rad, -kPi / 4, 0.02);
  EXPECT_LT(s.angle_error_rad, 0.02);
}

TEST(TrailSuccessTest, AlignedIsReportedBesideHitsNotInsteadOfThem) {
  // Parallel to the trail but 30 px off it: a miss that still runs along the trail.
  const TrailFrameScore s = ScoreTrailFrame(DiagonalStrip(30), DiagonalTrail());
  EXPECT_FALSE(s.hit);
  EXPECT_TRUE(s.aligned);
}

TEST(TrailSuccessTest, CrossingTheTrailIsNotAligned) {
  // A strip perpendicular to the band (bottom-left to top-right), crossing it at the centre.
  cv::Mat h(200, 200, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 200; ++v)
    for (int u = 70; u <= 130; ++u)
      if (std::abs(u + v - 200) <= 3) h.at<uchar>(v, u) = 255;
  const TrailFrameScore s = ScoreTrailFrame(h, DiagonalTrail());
  EXPECT_TRUE(s.elongated);
  EXPECT_FALSE(s.aligned);
  EXPECT_FALSE(s.hit);
  EXPECT_NEAR(s.hypothesis_direction_rad, kPi / 4, 0.01);
  EXPECT_NEAR(s.angle_error_rad, kPi / 2, 0.05);
}

TEST(TrailSuccessTest, CompactHypothesisIsNotJudgedForAlignment) {
  cv::Mat h(200, 200, CV_8UC1, cv::Scalar(0));
  h(cv::Rect(95, 95, 10, 10)).setTo(255);
  const TrailFrameScore s = ScoreTrailFrame(h, DiagonalTrail());
  EXPECT_FALSE(s.elongated);
  EXPECT_FALSE(s.aligned);
  EXPECT_NEAR(s.axis_ratio, 1.0, 1e-9);
}

TEST(TrailSuccessTest, ElongatedFarFromTheTrailIsJudgedNotAligned) {
  cv::Mat h(200, 200, CV_8UC1, cv::Scalar(0));
  h(cv::Rect(150, 10, 40, 4)).setTo(255);  // top-right corner, far from the band
  const TrailFrameScore s = ScoreTrailFrame(h, DiagonalTrail());
  EXPECT_TRUE(s.elongated);
  EXPECT_FALSE(s.aligned);
  EXPECT_FALSE(s.hit);
  EXPECT_NE(s.reason.find("no trail pixel"), std::string::npos);
}

TEST(TrailSuccessTest, PreDilatedOverloadAgreesAndSizesAreChecked) {
  const cv::Mat gt = VerticalTrail();
  const cv::Mat d = DilateTrailMask(gt, {});
  EXPECT_EQ(ScoreTrailFrameDilated(Columns(46, 65), gt, d).inside_pixels,
            ScoreTrailFrame(Columns(46, 65), gt).inside_pixels);
  EXPECT_THROW(ScoreTrailFrame(cv::Mat(50, 100, CV_8UC1, cv::Scalar(0)), gt),
               std::invalid_argument);
  EXPECT_THROW(ScoreTrailFrame(cv::Mat(100, 100, CV_32F, cv::Scalar(0)), gt),
               std::invalid_argument);
}

TEST(TrailSuccessTest, OptionsValidation) {
  TrailSuccessOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error));
  o.min_inside_fraction = 1.5;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("min_inside_fraction"), std::string::npos);
  EXPECT_THROW(ScoreTrailFrame(Columns(1, 2), VerticalTrail(), o), std::invalid_argument);
  o = {};
  o.min_axis_ratio = 0.5;
  EXPECT_FALSE(o.IsValid(nullptr));
}

}  // namespace
}  // namespace trailscope::eval
