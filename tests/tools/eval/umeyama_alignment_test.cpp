#include "trailscope/eval/umeyama_alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <stdexcept>

namespace trailscope::eval {
namespace {

std::vector<Eigen::Vector3d> RandomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

TEST(UmeyamaAlignmentTest, RecoversAKnownSimilarity) {
  const auto x = RandomPoints(30, 7);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(4, -2, 0.5);
  const double s = 2.5;
  std::vector<Eigen::Vector3d> y;
  for (const auto& p : x) y.push_back(s * R * p + t);
  const SimilarityTransform a = AlignUmeyama(x, y);
  ASSERT_TRUE(a.valid) << a.reason;
  EXPECT_NEAR(a.scale, s, 1e-12);
  EXPECT_LT((a.rotation - R).norm(), 1e-12);
  EXPECT_LT((a.translation - t).norm(), 1e-11);
  for (size_t i = 0; i < x.size(); ++i) EXPECT_LT((a.Apply(x[i]) - y[i]).norm(), 1e-11);
}

TEST(UmeyamaAlignmentTest, AgreesWithEigenOnNoisyData) {
  const auto x = RandomPoints(50, 11);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  std::vector<Eigen::Vector3d> y;
  Eigen::Matrix3Xd X(3, x.size()), Y(3, x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    y.push_back(0.7 * R * x[i] + Eigen::Vector3d(1, 2, 3) +
                Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    X.col(i) = x[i];
    Y.col(i) = y[i];
  }
  for (bool with_scale : {true, false}) {
    UmeyamaOptions o;
    o.with_scale = with_scale;
    const SimilarityTransform a = AlignUmeyama(x, y, o);
    const Eigen::Matrix4d reference = Eigen::umeyama(X, Y, with_scale);
    ASSERT_TRUE(a.valid);
    const double scale = reference.block<3, 3>(0, 0).col(0).norm();
    EXPECT_NEAR(a.scale, scale, 1e-9);
    EXPECT_LT((a.scale * a.rotation - reference.block<3, 3>(0, 0)).norm(), 1e-9);
    EXPECT_LT((a.translation - reference.block<3, 1>(0, 3)).norm(), 1e-9);
  }
}

TEST(UmeyamaAlignmentTest, Se3OptionKeepsUnitScale) {
  const auto x = RandomPoints(10, 5);
  std::vector<Eigen::Vector3d> y;
  for (const auto& p : x) y.push_back(3.0 * p);
  UmeyamaOptions o;
  o.with_scale = false;
  const SimilarityTransform a = AlignUmeyama(x, y, o);
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.scale, 1.0);
  EXPECT_LT((a.rotation - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(UmeyamaAlignmentTest, MirroredPointsStillGiveARotation) {
  const auto x = RandomPoints(20, 9);
  std::vector<Eigen::Vector3d> y;
  for (const auto& p : x) y.emplace_back(p.x(), p.y(), -p.z());
  const SimilarityTransform a = AlignUmeyama(x, y);
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.rotation.determinant(), 1.0, 1e-12);
}

TEST(UmeyamaAlignmentTest, DegenerateInputsSayWhy) {
  std::vector<Eigen::Vector3d> line, two = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)};
  for (int i = 0; i < 5; ++i) line.emplace_back(i, 2.0 * i, 0);
  EXPECT_FALSE(AlignUmeyama(two, two).valid);
  const SimilarityTransform collinear = AlignUmeyama(line, line);
  EXPECT_FALSE(collinear.valid);
  EXPECT_NE(collinear.reason.find("collinear"), std::string::npos);
  const std::vector<Eigen::Vector3d> same(4, Eigen::Vector3d(1, 1, 1));
  EXPECT_NE(AlignUmeyama(same, same).reason.find("identical"), std::string::npos);
  EXPECT_THROW(AlignUmeyama(line, two), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
