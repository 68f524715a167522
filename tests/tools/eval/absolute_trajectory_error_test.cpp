#include "trailscope/eval/absolute_trajectory_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace trailscope::eval {
namespace {

// A helix: non-collinear, non-planar camera centres, one pose every 1/30 s.
records::Trajectory Helix(int n) {
  records::Trajectory t;
  for (int i = 0; i < n; ++i) {
    records::StampedPose p;
    p.t_ns = std::llround((100.0 + i / 30.0) * 1e9);
    p.position = Eigen::Vector3d(std::cos(0.3 * i), std::sin(0.3 * i), 0.05 * i);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()));
    t.push_back(p);
  }
  return t;
}

TEST(AbsoluteTrajectoryErrorTest, KnownSimilarityAlignsToZeroErrorAndIsRecovered) {
  const records::Trajectory gt = Helix(40);
  // The estimate lives in its own world: p_est = (R⁻¹(p_gt − t))/s, timestamps 5 ms late.
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(10, -3, 2);
  const double s = 4.0;
  records::Trajectory est;
  for (const auto& g : gt) {
    records::StampedPose p = g;
    p.t_ns += 5000000;
    p.position = R.transpose() * (g.position - t) / s;
    est.push_back(p);
  }
  const AteResult ate = ComputeAte(est, gt);
  ASSERT_TRUE(ate.valid) << ate.reason;
  EXPECT_EQ(ate.pairs.size(), 40u);
  EXPECT_LT(ate.error.rmse, 1e-12);
  EXPECT_LT(ate.error.max, 1e-12);
  EXPECT_NEAR(ate.alignment.scale, s, 1e-12);
  EXPECT_LT((ate.alignment.rotation - R).norm(), 1e-12);
  EXPECT_LT((ate.alignment.translation - t).norm(), 1e-12);
}

// A square loop in the z = 0 plane, each corner twice, the estimate off by +δ, then −δ along z:
// the noise is uncorrelated with the positions, so SE(3) alignment is the identity.
void SquareWithNoise(double delta, records::Trajectory* gt, records::Trajectory* est) {
  const double corners[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};
  for (int i = 0; i < 8; ++i) {
    records::StampedPose g;
    g.t_ns = i * 1000000000LL;
    g.position = Eigen::Vector3d(corners[i % 4][0], corners[i % 4][1], 0);
    records::StampedPose e = g;
    e.position.z() = i < 4 ? delta : -delta;
    gt->push_back(g);
    est->push_back(e);
  }
}

TEST(AbsoluteTrajectoryErrorTest, KnownNoiseGivesKnownRmseSe3) {
  records::Trajectory gt, est;
  SquareWithNoise(0.1, &gt, &est);
  AteOptions o;
  o.alignment.with_scale = false;
  const AteResult ate = ComputeAte(est, gt, o);
  ASSERT_TRUE(ate.valid) << ate.reason;
  EXPECT_NEAR(ate.error.rmse, 0.1, 1e-12);
  EXPECT_NEAR(ate.error.mean, 0.1, 1e-12);
  EXPECT_NEAR(ate.error.median, 0.1, 1e-12);
  EXPECT_NEAR(ate.gt_path_length, 14.0, 1e-12);  // 7 sides of length 2
  EXPECT_NEAR(ate.rmse_fraction_of_path, 0.1 / 14.0, 1e-12);
}

TEST(AbsoluteTrajectoryErrorTest, KnownNoiseGivesKnownRmseSim3) {
  // With scale, Umeyama shrinks the estimate: c = Σ‖g‖² / (Σ‖g‖² + nδ²) = 16 / (16 + 8δ²), and
  // every error is sqrt((1 − c)²·‖g‖² + c²δ²) with ‖g‖² = 2.
  const double delta = 0.3;
  records::Trajectory gt, est;
  SquareWithNoise(delta, &gt, &est);
  const AteResult ate = ComputeAte(est, gt);
  ASSERT_TRUE(ate.valid) << ate.reason;
  const double c = 16.0 / (16.0 + 8.0 * delta * delta);
  EXPECT_NEAR(ate.alignment.scale, c, 1e-12);
  const double expected = std::sqrt((1 - c) * (1 - c) * 2.0 + c * c * delta * delta);
  EXPECT_NEAR(ate.error.rmse, expected, 1e-12);
  EXPECT_LT(ate.error.rmse, delta);  // the scale absorbs part of the noise
}

TEST(AbsoluteTrajectoryErrorTest, TooFewAssociationsIsAReasonNotACrash) {
  records::Trajectory gt = Helix(10), est = Helix(10);
  for (auto& p : est) p.t_ns += 1000000000;  // no overlap in time
  const AteResult ate = ComputeAte(est, gt);
  EXPECT_FALSE(ate.valid);
  EXPECT_NE(ate.reason.find("0 associated"), std::string::npos) << ate.reason;
}

// The cores' tests pair positions themselves: the same numbers as ComputeAte without association.
TEST(AbsoluteTrajectoryErrorTest, PairedPositionsGiveComputeAtesNumbers) {
  const records::Trajectory gt = Helix(40);
  records::Trajectory est = gt;
  std::vector<Eigen::Vector3d> e, g;
  for (size_t i = 0; i < gt.size(); ++i) {
    est[i].position = 0.5 * gt[i].position + Eigen::Vector3d(1, 2, 3) +
                      Eigen::Vector3d(0, 0, i % 2 ? 0.01 : -0.01);
    e.push_back(est[i].position);
    g.push_back(gt[i].position);
  }
  const AteResult a = ComputeAte(est, gt), b = AteOfPositions(e, g);
  ASSERT_TRUE(a.valid && b.valid) << a.reason << b.reason;
  EXPECT_TRUE(b.pairs.empty());
  EXPECT_EQ(a.error.rmse, b.error.rmse);
  EXPECT_EQ(a.gt_path_length, b.gt_path_length);
  EXPECT_EQ(a.rmse_fraction_of_path, b.rmse_fraction_of_path);
  EXPECT_NEAR(b.alignment.scale, 2.0, 0.01);  // the ±1 cm noise moves it by ~0.001
  EXPECT_EQ(AteOfPositions({e[0], e[1]}, {g[0], g[1]}).reason,
            "alignment failed: too few point pairs (2 < 3)");
  EXPECT_THROW(AteOfPositions(e, {g[0]}), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
