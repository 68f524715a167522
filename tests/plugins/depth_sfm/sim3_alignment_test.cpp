#include "trailscope/depth_sfm/sim3_alignment.h"

#include <gtest/gtest.h>

#include <random>

namespace trailscope::depth_sfm {
namespace {

TEST(Sim3Alignment, RecoversKnownSimilarity) {
  std::vector<Eigen::Vector3d> gt, est;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(3, -1, 2);
  const double s = 4.2;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d p(0.1 * i, std::sin(0.2 * i), 0.05 * i * i / 50.0);
    est.push_back(p);
    gt.push_back(s * R * p + t);
  }
  const Sim3Alignment a = AlignSim3(est, gt);
  ASSERT_TRUE(a.ok);
  EXPECT_NEAR(a.scale, s, 1e-9);
  EXPECT_LT((a.R - R).norm(), 1e-9);
  EXPECT_LT((a.t - t).norm(), 1e-9);
  EXPECT_LT(a.ate_rmse, 1e-9);
  double length = 0;
  for (int i = 1; i < 50; ++i) length += (gt[i] - gt[i - 1]).norm();
  EXPECT_NEAR(a.path_length, length, 1e-12);
}

TEST(Sim3Alignment, AteMeasuresNoise) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 0.01);
  std::vector<Eigen::Vector3d> gt, est;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(std::cos(0.01 * i), std::sin(0.01 * i), 0.001 * i);
    gt.push_back(p);
    est.push_back(0.5 * p + Eigen::Vector3d(g(rng), g(rng), g(rng)));
  }
  const Sim3Alignment a = AlignSim3(est, gt);
  ASSERT_TRUE(a.ok);
  // est noise 0.01 per axis, scaled by 2 into gt units: RMSE ~ 2 * 0.01 * sqrt(3).
  EXPECT_NEAR(a.ate_rmse, 0.02 * std::sqrt(3.0), 0.004);
}

TEST(Sim3Alignment, TooFewPointsOrMismatch) {
  EXPECT_FALSE(AlignSim3({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 0}, {1, 0, 0}}).ok);
  EXPECT_THROW(AlignSim3({{0, 0, 0}}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::depth_sfm
