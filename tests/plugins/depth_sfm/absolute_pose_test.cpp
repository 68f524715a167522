#include "trailscope/depth_sfm/absolute_pose.h"

#include <gtest/gtest.h>

#include <random>

namespace trailscope::depth_sfm {
namespace {

// The 640x480 test camera: fx = fy = 500, the principal point at the image centre.
const PinholeCamera kCamera{500, 500, 319.5, 239.5, 640, 480};

struct Scene {
  std::vector<Eigen::Vector2d> px;
  std::vector<Eigen::Vector3d> X;
  std::vector<bool> outlier;
};

Eigen::Isometry3d TruePose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // T_world_cam
  T.linear() = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(1.0, -0.2, 0.5);
  return T;
}

Scene MakeScene(const Eigen::Isometry3d& T_world_cam, double noise_px, double outlier_fraction,
                uint32_t seed, int n = 200) {
  const PinholeCamera K = kCamera;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, noise_px);
  Scene s;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p(u(rng) * K.width, u(rng) * K.height);
    const double z = 1.5 + 5 * u(rng);
    const Eigen::Vector3d Xc(z * (p.x() - K.cx) / K.fx, z * (p.y() - K.cy) / K.fy, z);
    const bool out = u(rng) < outlier_fraction;
    s.X.push_back(T_world_cam * Xc);
    s.px.push_back(out ? Eigen::Vector2d(u(rng) * K.width, u(rng) * K.height)
                       : Eigen::Vector2d(p + Eigen::Vector2d(g(rng), g(rng))));
    s.outlier.push_back(out);
  }
  return s;
}

double RotErrDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

void ExpectRecovers(AbsolutePoseAlgorithm algorithm) {
  const Scene s = MakeScene(TruePose(), 0.5, 0.3, 1);
  TrackingOptions o;
  o.algorithm = algorithm;
  const AbsolutePoseResult r = EstimateAbsolutePose(s.px, s.X, kCamera, o, 5);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(RotErrDeg(r.T_world_cam, TruePose()), 0.1);
  EXPECT_LT((r.T_world_cam.translation() - TruePose().translation()).norm(), 0.01);
  int wrong = 0;
  for (size_t i = 0; i < s.px.size(); ++i) wrong += (r.inlier[i] != 0) == s.outlier[i];
  EXPECT_LE(wrong, 6);  // a random "outlier" pixel can land near its true projection
  EXPECT_LT(r.rmse_px, 1.0);
}

TEST(AbsolutePose, KneipP3pRecoversKnownPose) { ExpectRecovers(AbsolutePoseAlgorithm::kKneip); }
TEST(AbsolutePose, EpnpRecoversKnownPose) { ExpectRecovers(AbsolutePoseAlgorithm::kEpnp); }

TEST(AbsolutePose, RefinementConvergesFromPerturbedPose) {
  const Scene s = MakeScene(TruePose(), 0.0, 0.0, 2);
  Eigen::Isometry3d start = TruePose();
  start.linear() =
      start.linear() *
      Eigen::AngleAxisd(0.02, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  start.translation() += Eigen::Vector3d(0.05, -0.03, 0.04);
  const RefinementResult r = RefinePose(s.px, s.X, {}, kCamera, start, 20, 2.45);
  EXPECT_LT(r.final_cost, 1e-8 * (1 + r.initial_cost));
  EXPECT_LT(RotErrDeg(r.T_world_cam, TruePose()), 1e-5);
  EXPECT_LT((r.T_world_cam.translation() - TruePose().translation()).norm(), 1e-6);
}

TEST(AbsolutePose, FailsHonestlyOnTooFewPointsOrGarbage) {
  const Scene few = MakeScene(TruePose(), 0.0, 0.0, 3, 10);
  const AbsolutePoseResult a = EstimateAbsolutePose(few.px, few.X, kCamera, TrackingOptions(), 1);
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.reason.find("too few"), std::string::npos) << a.reason;
  const Scene garbage = MakeScene(TruePose(), 0.0, 1.0, 4);  // every pixel random
  const AbsolutePoseResult b =
      EstimateAbsolutePose(garbage.px, garbage.X, kCamera, TrackingOptions(), 1);
  EXPECT_FALSE(b.ok) << "inliers " << b.num_inliers;
  EXPECT_THROW(EstimateAbsolutePose(few.px, garbage.X, kCamera, TrackingOptions(), 1),
               std::invalid_argument);
}

TEST(AbsolutePose, SameSeedSameResult) {
  const Scene s = MakeScene(TruePose(), 0.5, 0.4, 5);
  const auto a = EstimateAbsolutePose(s.px, s.X, kCamera, TrackingOptions(), 9);
  const auto b = EstimateAbsolutePose(s.px, s.X, kCamera, TrackingOptions(), 9);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.T_world_cam.matrix(), b.T_world_cam.matrix());
  EXPECT_EQ(a.inlier, b.inlier);
}

}  // namespace
}  // namespace trailscope::depth_sfm
