#include "trailscope/depth_sfm/triangulation.h"

#include <gtest/gtest.h>

namespace trailscope::depth_sfm {
namespace {

// The 640x480 test camera: fx = fy = 500, the principal point at the image centre.
const PinholeCamera kCamera{500, 500, 319.5, 239.5, 640, 480};

PinholeCamera K() { return kCamera; }

// Camera at centre c looking down +z (identity rotation): T_cam_world = translation(-c).
Eigen::Isometry3d CamAt(const Eigen::Vector3d& c) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = -c;
  return T;
}

TriangulationView View(const Eigen::Isometry3d& T_cw, const Eigen::Vector3d& X) {
  return {T_cw, K().Project(T_cw * X)};
}

TEST(Triangulation, RecoversExactPoint) {
  const Eigen::Vector3d X(0.3, -0.2, 4.0);
  const std::vector<TriangulationView> views = {
      View(CamAt({0, 0, 0}), X), View(CamAt({0.5, 0, 0}), X), View(CamAt({0.2, 0.3, 0.4}), X)};
  const TriangulationResult r = Triangulate(views, K(), TriangulationOptions());
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  EXPECT_LT((r.X_world - X).norm(), 1e-6);
  EXPECT_LT(r.max_reprojection_error_px, 1e-6);
  EXPECT_NEAR(r.parallax_deg, 7.4, 0.3);  // widest pair: the 0.58 m baseline at 4 m
}

TEST(Triangulation, RejectsPointBehindTheCameras) {
  // Pixels of a point 5 m behind both cameras: the DLT finds it there (it is sign-blind), the
  // cheirality check must reject it.
  const Eigen::Vector3d X(0.2, 0.1, -5.0);
  std::vector<TriangulationView> views;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}) {
    const Eigen::Vector3d Xc = CamAt(c) * X;
    views.push_back({CamAt(c), Eigen::Vector2d(K().fx * Xc.x() / Xc.z() + K().cx,
                                               K().fy * Xc.y() / Xc.z() + K().cy)});
  }
  const TriangulationResult r = Triangulate(views, K(), TriangulationOptions());
  EXPECT_EQ(r.status, TriangulationStatus::kBehindCamera);
}

TEST(Triangulation, RejectsLargeReprojectionError) {
  const Eigen::Vector3d X(0.3, -0.2, 4.0);
  std::vector<TriangulationView> views = {View(CamAt({0, 0, 0}), X), View(CamAt({0.5, 0, 0}), X),
                                          View(CamAt({0.2, 0.3, 0.4}), X)};
  views[2].pixel += Eigen::Vector2d(0, 12);  // one inconsistent view
  const TriangulationResult r = Triangulate(views, K(), TriangulationOptions());
  EXPECT_EQ(r.status, TriangulationStatus::kReprojectionError);
  EXPECT_GT(r.max_reprojection_error_px, TriangulationOptions().max_reprojection_error_px);
  // The same views pass with a looser threshold: the check, not the solver, rejected them.
  TriangulationOptions loose;
  loose.max_reprojection_error_px = 20;
  EXPECT_TRUE(Triangulate(views, K(), loose).ok());
}

TEST(Triangulation, RejectsLowParallax) {
  const Eigen::Vector3d X(0.0, 0.0, 10.0);
  const std::vector<TriangulationView> views = {View(CamAt({0, 0, 0}), X),
                                                View(CamAt({0.01, 0, 0}), X)};
  const TriangulationResult r = Triangulate(views, K(), TriangulationOptions());
  EXPECT_EQ(r.status, TriangulationStatus::kLowParallax);
  EXPECT_NEAR(r.parallax_deg, 0.0573, 0.002);
}

TEST(Triangulation, NeedsTwoViews) {
  const std::vector<TriangulationView> one = {View(CamAt({0, 0, 0}), {0, 0, 3})};
  EXPECT_EQ(Triangulate(one, K(), TriangulationOptions()).status, TriangulationStatus::kDegenerate);
}

TEST(Triangulation, RayAngle) {
  EXPECT_NEAR(RayAngleDeg({1, 0, 0}, {0, 1, 0}), 90.0, 1e-12);
  EXPECT_NEAR(RayAngleDeg({1, 0, 0}, {1, 0, 0}), 0.0, 1e-12);
  EXPECT_NEAR(RayAngleDeg({1, 0, 0}, {1, 1, 0}), 45.0, 1e-12);
}

}  // namespace
}  // namespace trailscope::depth_sfm
