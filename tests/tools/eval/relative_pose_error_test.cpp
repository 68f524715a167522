#include "trailscope/eval/relative_pose_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

// Ground truth: 5 poses, 1 m apart along x, no rotation. Estimate: the same, except that pose 2
// is 0.1 m off in y and turned by θ about z.
constexpr double kTheta = 0.05;

void Fixture(records::Trajectory* gt, records::Trajectory* est) {
  for (int i = 0; i < 5; ++i) {
    records::StampedPose p;
    p.t_ns = i * 1000000000LL;
    p.position = Eigen::Vector3d(i, 0, 0);
    gt->push_back(p);
    if (i == 2) {
      p.position.y() = 0.1;
      p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(kTheta, Eigen::Vector3d::UnitZ()));
    }
    est->push_back(p);
  }
}

TEST(RelativePoseErrorTest, HandComputedDeltaOne) {
  records::Trajectory gt, est;
  Fixture(&gt, &est);
  RpeOptions o;
  o.scale_from_sim3 = false;  // collinear positions, metric estimate
  const RpeResult r = ComputeRpe(est, gt, o);
  ASSERT_TRUE(r.valid) << r.reason;
  ASSERT_EQ(r.relative_pairs, 4);
  // (1,2): E = (Rz(θ), (0, 0.1, 0)).
  // (2,3): P = (Rz(−θ), Rz(−θ)(1, −0.1, 0)), E = Q⁻¹P = (Rz(−θ), Rz(−θ)(1, −0.1, 0) − (1, 0, 0)).
  const double c = std::cos(kTheta), s = std::sin(kTheta);
  const double e23 = std::hypot(c - 0.1 * s - 1.0, -s - 0.1 * c);
  const std::vector<double> expected_t = {0.0, 0.1, e23, 0.0};
  const std::vector<double> expected_r = {0.0, kTheta, kTheta, 0.0};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(r.translation_errors[k], expected_t[k], 1e-12) << k;
    EXPECT_NEAR(r.rotation_errors_rad[k], expected_r[k], 1e-12) << k;
  }
  EXPECT_NEAR(r.translation.rmse, std::sqrt((0.01 + e23 * e23) / 4.0), 1e-12);
  EXPECT_NEAR(r.rotation_rad.mean, kTheta / 2, 1e-12);
  EXPECT_NEAR(r.rotation_rad.max, kTheta, 1e-12);
}

TEST(RelativePoseErrorTest, HandComputedDeltaTwo) {
  records::Trajectory gt, est;
  Fixture(&gt, &est);
  RpeOptions o;
  o.scale_from_sim3 = false;
  o.delta = 2;
  const RpeResult r = ComputeRpe(est, gt, o);
  ASSERT_TRUE(r.valid);
  ASSERT_EQ(r.relative_pairs, 3);
  const double c = std::cos(kTheta), s = std::sin(kTheta);
  EXPECT_NEAR(r.translation_errors[0], 0.1, 1e-12);  // (0,2)
  EXPECT_NEAR(r.translation_errors[1], 0.0, 1e-12);  // (1,3)
  EXPECT_NEAR(r.translation_errors[2], std::hypot(2 * c - 0.1 * s - 2.0, -2 * s - 0.1 * c),
              1e-12);  // (2,4)
}

TEST(RelativePoseErrorTest, MonocularScaleIsRemoved) {
  records::Trajectory gt, est;
  for (int i = 0; i < 20; ++i) {
    records::StampedPose p;
    p.t_ns = i * 1000000000LL;
    p.position = Eigen::Vector3d(std::cos(0.2 * i), std::sin(0.2 * i), 0.1 * i);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * i, Eigen::Vector3d::UnitZ()));
    gt.push_back(p);
    p.position *= 0.5;  // half scale
    est.push_back(p);
  }
  const RpeResult scaled = ComputeRpe(est, gt);
  ASSERT_TRUE(scaled.valid);
  EXPECT_NEAR(scaled.scale, 2.0, 1e-12);
  EXPECT_LT(scaled.translation.max, 1e-12);
  RpeOptions metric;
  metric.scale_from_sim3 = false;
  EXPECT_GT(ComputeRpe(est, gt, metric).translation.max, 0.05);
}

TEST(RelativePoseErrorTest, InvalidInputs) {
  records::Trajectory gt, est;
  Fixture(&gt, &est);
  RpeOptions o;
  o.delta = 0;
  EXPECT_THROW(ComputeRpe(est, gt, o), std::invalid_argument);
  o.delta = 5;
  o.scale_from_sim3 = false;
  EXPECT_FALSE(ComputeRpe(est, gt, o).valid);
}

}  // namespace
}  // namespace trailscope::eval
