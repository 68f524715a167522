#include "trailscope/depth_sfm/relative_pose.h"

#include <gtest/gtest.h>

#include <random>

namespace trailscope::depth_sfm {
namespace {

// The 640x480 test camera: fx = fy = 500, the principal point at the image centre.
const PinholeCamera kCamera{500, 500, 319.5, 239.5, 640, 480};

struct TwoViews {
  std::vector<Eigen::Vector2d> a, b;
  std::vector<Eigen::Vector3d> X_ref;  // ground-truth points in the reference camera
  std::vector<bool> outlier;
};

// Points 2..6 m in front of the reference camera, seen from T_ref_cur; Gaussian pixel noise and a
// fraction of correspondences replaced by random pixels.
TwoViews MakeViews(const Eigen::Isometry3d& T_ref_cur, double noise_px, double outlier_fraction,
                   uint32_t seed, int n = 300) {
  const PinholeCamera K = kCamera;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, noise_px);
  TwoViews v;
  const Eigen::Isometry3d T_cur_ref = T_ref_cur.inverse();
  while (static_cast<int>(v.a.size()) < n) {
    const double z = 2 + 4 * u(rng);
    const Eigen::Vector3d X((u(rng) - 0.5) * 1.2 * z, (u(rng) - 0.5) * 0.9 * z, z);
    const Eigen::Vector3d Xc = T_cur_ref * X;
    if (Xc.z() < 0.5) continue;
    const Eigen::Vector2d pa = K.Project(X), pb = K.Project(Xc);
    if (pb.x() < 0 || pb.y() < 0 || pb.x() >= K.width || pb.y() >= K.height) continue;
    const bool out = u(rng) < outlier_fraction;
    v.a.push_back(pa + Eigen::Vector2d(g(rng), g(rng)));
    v.b.push_back(out ? Eigen::Vector2d(u(rng) * K.width, u(rng) * K.height)
                      : Eigen::Vector2d(pb + Eigen::Vector2d(g(rng), g(rng))));
    v.X_ref.push_back(X);
    v.outlier.push_back(out);
  }
  return v;
}

Eigen::Isometry3d Motion(double yaw_deg, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = t;
  return T;
}

double RotationErrorDeg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle() * 180 / M_PI;
}

void ExpectRecovers(RelativePoseAlgorithm algorithm) {
  const Eigen::Isometry3d truth = Motion(4.0, {0.3, 0.05, 0.15});
  const TwoViews v = MakeViews(truth, 0.3, 0.2, 5);
  InitOptions init;
  init.algorithm = algorithm;
  init.min_inlier_ratio = 0.6;  // 20% outliers by construction
  const TwoViewResult r = InitializeTwoView(v.a, v.b, kCamera, init, TriangulationOptions(), 42);
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_LT(RotationErrorDeg(r.T_ref_cur.linear(), truth.linear()), 0.2);
  const double dir_err = std::acos(std::clamp(
      r.T_ref_cur.translation().normalized().dot(truth.translation().normalized()), -1.0, 1.0));
  EXPECT_LT(dir_err * 180 / M_PI, 2.0);
  // Outliers are not triangulated; structure matches the truth up to the one scale.
  int outliers_used = 0;
  std::vector<double> ratio;
  for (size_t k = 0; k < r.point_index.size(); ++k) {
    outliers_used += v.outlier[r.point_index[k]];
    ratio.push_back(v.X_ref[r.point_index[k]].z() / r.points_ref[k].z());
  }
  EXPECT_LE(outliers_used, 2);
  EXPECT_GE(static_cast<int>(r.point_index.size()), 200);
  std::sort(ratio.begin(), ratio.end());
  const double s = ratio[ratio.size() / 2];
  EXPECT_NEAR(s * r.T_ref_cur.translation().norm(), truth.translation().norm(), 0.02);
  int close = 0;
  for (size_t k = 0; k < r.point_index.size(); ++k)
    close += (s * r.points_ref[k] - v.X_ref[r.point_index[k]]).norm() <
             0.05 * v.X_ref[r.point_index[k]].z();
  EXPECT_GE(close, 0.9 * r.point_index.size());
}

TEST(RelativePose, NisterRecoversKnownMotionUpToScale) {
  ExpectRecovers(RelativePoseAlgorithm::kNister);
}
TEST(RelativePose, SteweniusRecoversKnownMotionUpToScale) {
  ExpectRecovers(RelativePoseAlgorithm::kStewenius);
}

TEST(RelativePose, MapScaleIsMedianDepthOne) {
  const TwoViews v = MakeViews(Motion(2.0, {0.4, 0, 0.1}), 0.2, 0.0, 6);
  const TwoViewResult r =
      InitializeTwoView(v.a, v.b, kCamera, InitOptions(), TriangulationOptions(), 1);
  ASSERT_TRUE(r.ok) << r.reason;
  std::vector<double> z;
  for (const auto& X : r.points_ref) z.push_back(X.z());
  std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
  EXPECT_NEAR(z[z.size() / 2], 1.0, 1e-9);
}

TEST(RelativePose, PureRotationIsRejectedForParallax) {
  const TwoViews v = MakeViews(Motion(5.0, {0, 0, 0}), 0.3, 0.0, 7);
  const TwoViewResult r =
      InitializeTwoView(v.a, v.b, kCamera, InitOptions(), TriangulationOptions(), 3);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.reason.empty());
}

TEST(RelativePose, TooFewCorrespondences) {
  const TwoViews v = MakeViews(Motion(2.0, {0.3, 0, 0}), 0.0, 0.0, 8, 20);
  const TwoViewResult r =
      InitializeTwoView(v.a, v.b, kCamera, InitOptions(), TriangulationOptions(), 3);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("too few"), std::string::npos) << r.reason;
}

TEST(RelativePose, SameSeedSameResultDifferentSeedStillCorrect) {
  const Eigen::Isometry3d truth = Motion(3.0, {0.3, 0.0, 0.1});
  const TwoViews v = MakeViews(truth, 0.5, 0.25, 9);
  InitOptions init;
  init.min_inlier_ratio = 0.6;
  const auto a = InitializeTwoView(v.a, v.b, kCamera, init, TriangulationOptions(), 77);
  const auto b = InitializeTwoView(v.a, v.b, kCamera, init, TriangulationOptions(), 77);
  const auto c = InitializeTwoView(v.a, v.b, kCamera, init, TriangulationOptions(), 78);
  ASSERT_TRUE(a.ok && b.ok && c.ok);
  EXPECT_EQ(a.T_ref_cur.matrix(), b.T_ref_cur.matrix());
  EXPECT_EQ(a.point_index, b.point_index);
  EXPECT_LT(RotationErrorDeg(c.T_ref_cur.linear(), truth.linear()), 0.3);
}

}  // namespace
}  // namespace trailscope::depth_sfm
