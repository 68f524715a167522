#include "trailscope/depth_lsd/evaluation.h"

#include <gtest/gtest.h>

#include <random>

namespace trailscope::depth_lsd {
namespace {

TEST(EvaluationTest, UmeyamaRecoversKnownSimilarity) {
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 1);
  Vec7 xi;
  xi << 1, -2, 0.5, 0.3, -0.7, 0.2, std::log(3.0);
  const Sim3 S = Sim3::Exp(xi);
  std::vector<Vec3> a, b;
  for (int i = 0; i < 30; ++i) {
    a.emplace_back(n(rng), n(rng), n(rng));
    b.push_back(S * a.back());
  }
  Sim3 est;
  ASSERT_TRUE(UmeyamaSim3(a, b, &est));
  EXPECT_LT((est.Matrix() - S.Matrix()).norm(), 1e-9);
  const TrajectoryAlignment al = AlignTrajectory(a, b);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.ate_rmse, 1e-9);
  EXPECT_GT(al.path_length, 0);
}

TEST(EvaluationTest, RejectsDegenerateInput) {
  Sim3 S;
  EXPECT_FALSE(UmeyamaSim3({Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)},
                           {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}, &S));
  EXPECT_FALSE(UmeyamaSim3({Vec3(1, 1, 1)}, {Vec3(0, 0, 0)}, &S));
}

}  // namespace
}  // namespace trailscope::depth_lsd
