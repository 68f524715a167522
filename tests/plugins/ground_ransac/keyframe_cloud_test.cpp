#include "trailscope/ground_ransac/keyframe_cloud.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "synthetic_scene.h"

namespace trailscope::ground_ransac {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

KeyframeView SmallKeyframe(DepthDensity density) {
  KeyframeView kf;
  kf.density = density;
  kf.camera = PinholeCamera{100.0, 110.0, 4.0, 3.0, 9, 7};
  kf.inverse_depth = cv::Mat(7, 9, CV_32F, cv::Scalar(0.5f));  // depth 2
  kf.variance = cv::Mat(7, 9, CV_32F, cv::Scalar(1e-6f));
  return kf;
}

TEST(BackProjectTest, PinholeFormulaAndSkips) {
  KeyframeView kf = SmallKeyframe(DepthDensity::kDense);
  kf.inverse_depth.at<float>(0, 0) = kNaN;
  kf.inverse_depth.at<float>(0, 1) = -1.0f;
  kf.inverse_depth.at<float>(0, 2) = std::numeric_limits<float>::infinity();
  kf.inverse_depth.at<float>(6, 8) = 0.25f;  // depth 4
  BackProjectionStats stats;
  const auto pts = BackProjectKeyframe(kf, BackProjectionOptions{}, &stats);
  EXPECT_EQ(stats.pixels_with_depth, 63 - 3);
  EXPECT_EQ(stats.points, 60);
  ASSERT_EQ(pts.size(), 60u);
  // Last pixel (u = 8, v = 6), depth 4: X = ((8 − 4)/100, (6 − 3)/110, 1)·4.
  EXPECT_NEAR(pts.back().x(), 0.16f, 1e-6f);
  EXPECT_NEAR(pts.back().y(), 12.0f / 110.0f, 1e-6f);
  EXPECT_NEAR(pts.back().z(), 4.0f, 1e-6f);
}

TEST(BackProjectTest, ConfidenceTestIsRelativeToKeyframeScale) {
  // D = 1/mean ρ = 2. Threshold σ²·d⁴/D² <= 1e-3 ⇒ σ² <= 1e-3·4/16 = 2.5e-4 at d = 2.
  KeyframeView kf = SmallKeyframe(DepthDensity::kDense);
  kf.variance.at<float>(2, 2) = 2.4e-4f;  // kept
  kf.variance.at<float>(2, 3) = 2.6e-4f;  // rejected
  kf.variance.at<float>(2, 4) = kNaN;     // rejected: unknown variance
  BackProjectionStats stats;
  BackProjectKeyframe(kf, BackProjectionOptions{}, &stats);
  EXPECT_EQ(stats.rejected_variance, 2);
  EXPECT_EQ(stats.points, 61);
  EXPECT_NEAR(stats.reference_depth, 2.0, 1e-9);

  // Scale invariance: depth ×10 (ρ /10, σ² /100) rejects the same pixels.
  KeyframeView scaled = kf;
  scaled.inverse_depth = kf.inverse_depth / 10.0;
  scaled.variance = kf.variance / 100.0;
  BackProjectionStats stats_scaled;
  BackProjectKeyframe(scaled, BackProjectionOptions{}, &stats_scaled);
  EXPECT_EQ(stats_scaled.rejected_variance, 2);
  EXPECT_EQ(stats_scaled.points, 61);
}

TEST(BackProjectTest, NeighbourSupportOnlyForSemiDense) {
  KeyframeView kf = SmallKeyframe(DepthDensity::kSemiDense);
  kf.inverse_depth.setTo(kNaN);
  // A solid 5x5 block: interior (3x3) pixels have 9/9 support; edges 6/9, corners 4/9.
  kf.inverse_depth(cv::Rect(2, 1, 5, 5)).setTo(0.5f);
  kf.inverse_depth.at<float>(0, 8) = 0.5f;  // isolated pixel: 1/9
  BackProjectionStats stats;
  auto pts = BackProjectKeyframe(kf, BackProjectionOptions{}, &stats);
  EXPECT_EQ(stats.points, 9);
  EXPECT_EQ(stats.rejected_support, 26 - 9);
  // An outlier at the block's centre (ρ far beyond 2σ) has support 1/9 and is dropped; the other
  // eight interior pixels still have 8/9.
  kf.inverse_depth.at<float>(3, 4) = 0.9f;
  pts = BackProjectKeyframe(kf, BackProjectionOptions{}, &stats);
  EXPECT_EQ(stats.points, 8);
  for (const auto& p : pts) EXPECT_NEAR(p.z(), 2.0f, 1e-6f);

  kf.density = DepthDensity::kSparse;  // no support test
  BackProjectKeyframe(kf, BackProjectionOptions{}, &stats);
  EXPECT_EQ(stats.rejected_support, 0);
  EXPECT_EQ(stats.points, 26);
}

TEST(BackProjectTest, RejectsMalformedInput) {
  KeyframeView kf = SmallKeyframe(DepthDensity::kDense);
  kf.variance = cv::Mat(3, 3, CV_32F);
  EXPECT_THROW(BackProjectKeyframe(kf, {}), std::invalid_argument);
  kf = SmallKeyframe(DepthDensity::kDense);
  kf.inverse_depth.convertTo(kf.inverse_depth, CV_64F);
  EXPECT_THROW(BackProjectKeyframe(kf, {}), std::invalid_argument);
  kf = SmallKeyframe(DepthDensity::kDense);
  kf.camera.width = 10;
  EXPECT_THROW(BackProjectKeyframe(kf, {}), std::invalid_argument);
  BackProjectionOptions bad;
  bad.support_window = 2;
  std::string error;
  EXPECT_FALSE(bad.IsValid(&error));
  EXPECT_THROW(BackProjectKeyframe(SmallKeyframe(DepthDensity::kDense), bad),
               std::invalid_argument);
}

TEST(BackProjectTest, RenderedKeyframeLandsOnTheScene) {
  // Every back-projected point of an exact keyframe, moved to world, lies on the ground or an
  // object.
  const testing::Scene scene = testing::ForestScene();
  const Similarity3 T = testing::CameraPose({0, 0, 1.5}, 0.1, 0.05);
  const auto rendered = testing::RenderKeyframe(scene, T, testing::Camera640(), {});
  BackProjectionStats stats;
  const auto pts = BackProjectKeyframe(rendered.view, BackProjectionOptions{}, &stats);
  ASSERT_GT(pts.size(), 100000u);
  int on_ground = 0;
  for (const auto& p : pts)
    if (std::abs((T * p.cast<double>()).z()) < 1e-3) ++on_ground;
  EXPECT_GT(on_ground, static_cast<int>(pts.size()) / 2);
}

// Regression (issue 5): the paper's rule bounds the depth error σ²·d⁴ and so threw away every far
// pixel however well it was known (depth_oracle's exact depth reports σ = 1e-3 1/m: nothing beyond
// ~12 m survived on trailsim, half of the obstacles). The default rule bounds the height error,
// σ²·d⁴·cos²(ray, ground normal), with the same threshold; without a normal it is the paper's.
TEST(BackProjectTest, HeightRuleKeepsFarPixelsTheDepthRuleDrops) {
  // A 1x3 keyframe, principal point at the middle pixel, fx = fy = 100. Camera looking straight
  // along the horizon: ground normal = −y (up), rays of row v = cy are parallel to the ground.
  KeyframeView kf;
  kf.density = DepthDensity::kDense;
  kf.camera = PinholeCamera{100.0, 100.0, 1.0, 0.0, 3, 1};
  kf.inverse_depth = (cv::Mat_<float>(1, 3) << 0.2f, 1.0f / 40.0f, 0.2f);  // 5 m, 40 m, 5 m
  kf.variance = cv::Mat(1, 3, CV_32F, cv::Scalar(1e-6f));
  // D = 1/mean ρ = 1/0.141667 = 7.06 m; depth rule: σ²d⁴ <= 1e-3·D² ⇔ d <= 15.9 m.
  BackProjectionOptions depth_rule;
  depth_rule.confidence_rule = BackProjectionOptions::ConfidenceRule::kDepth;
  BackProjectionStats st;
  EXPECT_EQ(BackProjectKeyframe(kf, depth_rule, &st).size(), 2u);
  EXPECT_EQ(st.rejected_variance, 1);  // the 40 m pixel
  // Height rule with the normal: the 40 m pixel's ray is parallel to the ground (cos ≈ 0): kept.
  const Eigen::Vector3d up(0, -1, 0);
  EXPECT_EQ(BackProjectKeyframe(kf, BackProjectionOptions{}, &st, &up).size(), 3u);
  EXPECT_EQ(st.rejected_variance, 0);
  // No normal: the default falls back to the paper's rule.
  EXPECT_EQ(BackProjectKeyframe(kf, BackProjectionOptions{}, &st).size(), 2u);
  // A ray along the normal (cos = 1) is judged exactly like the depth rule: normal = optical axis.
  const Eigen::Vector3d along(0, 0, -1);
  EXPECT_EQ(BackProjectKeyframe(kf, BackProjectionOptions{}, &st, &along).size(), 2u);
  // Side pixels (u = 0, 2) have rays at atan(1/100) off the axis: still equal to the depth rule.
  EXPECT_EQ(st.rejected_variance, 1);
}

}  // namespace
}  // namespace trailscope::ground_ransac
