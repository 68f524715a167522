#include "trailscope/ground_ransac/geometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "synthetic_scene.h"

namespace trailscope::ground_ransac {
namespace {

TEST(Similarity3Test, InverseAndComposition) {
  const Similarity3 T = testing::CameraPose({1.0, -2.0, 3.0}, 0.3, -0.2, 0.7, 2.5);
  const Eigen::Vector3d x(0.4, -1.1, 7.0);
  EXPECT_NEAR((T.Inverse() * (T * x) - x).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((T * T.Inverse()) * x - x).norm(), 0.0, 1e-12);
  const Similarity3 U = testing::CameraPose({0.0, 1.0, 0.5}, -0.1, 0.4, -1.0, 0.5);
  EXPECT_NEAR(((T * U) * x - T * (U * x)).norm(), 0.0, 1e-12);
}

TEST(Similarity3Test, IsValidRejectsBadPoses) {
  Similarity3 T;
  std::string why;
  EXPECT_TRUE(T.IsValid(&why));
  T.scale = 0.0;
  EXPECT_FALSE(T.IsValid(&why));
  EXPECT_EQ(why, "similarity scale must be > 0 and finite");
  T.scale = 1.0;
  T.rotation(0, 0) = 2.0;
  EXPECT_FALSE(T.IsValid(&why));
  EXPECT_EQ(why, "rotation is not a proper rotation matrix");
  T.rotation = -Eigen::Matrix3d::Identity();  // reflection
  EXPECT_FALSE(T.IsValid(nullptr));
}

TEST(PlaneTest, TransformedKeepsPointsOnThePlane) {
  GroundPlane p;
  p.n = Eigen::Vector3d(0.1, -0.9, 0.3).normalized();
  p.d = 1.7;
  const Similarity3 T = testing::CameraPose({1.0, 2.0, 3.0}, 0.2, 0.1, 0.3, 3.0);
  const GroundPlane q = Transformed(p, T);
  // A point at signed height h in the old frame has height s·h in the new one.
  const Eigen::Vector3d x = Eigen::Vector3d(0.3, 0.2, 4.0);
  EXPECT_NEAR(q.SignedHeight(T * x), T.scale * p.SignedHeight(x), 1e-9);
  EXPECT_NEAR(q.n.norm(), 1.0, 1e-12);
}

TEST(AttitudeTest, LevelCamera) {
  const CameraAttitude a = AttitudeFromPlane(GroundPlane{{0, -1, 0}, 1.5}, testing::Camera640());
  EXPECT_DOUBLE_EQ(a.pitch_rad, 0.0);
  EXPECT_DOUBLE_EQ(a.roll_rad, 0.0);
  ASSERT_TRUE(a.horizon_row.has_value());
  EXPECT_DOUBLE_EQ(*a.horizon_row, 239.5);  // horizon through the principal point
}

TEST(AttitudeTest, PitchRollHorizonMatchAnalyticValues) {
  const PinholeCamera cam = testing::Camera640();
  for (double pitch : {-0.3, 0.0, 0.15, 0.5})
    for (double roll : {-0.4, 0.0, 0.25}) {
      const Similarity3 T = testing::CameraPose({0, 0, 1.5}, pitch, roll, 0.6);
      const GroundPlane g = testing::TrueGroundInCamera(T);
      EXPECT_NEAR(g.d, 1.5, 1e-12);  // camera height
      const CameraAttitude a = AttitudeFromPlane(g, cam);
      EXPECT_NEAR(a.pitch_rad, pitch, 1e-12);
      EXPECT_NEAR(a.roll_rad, roll, 1e-12);
      // n = (sin ρ cos β, −cos ρ cos β, −sin β) ⇒ v = cy − fy·tan β / cos ρ.
      ASSERT_TRUE(a.horizon_row.has_value());
      EXPECT_NEAR(*a.horizon_row, cam.cy - cam.fy * std::tan(pitch) / std::cos(roll), 1e-9);
      // The ray through (cx, horizon) is parallel to the plane.
      EXPECT_NEAR(g.n.dot(cam.Ray(cam.cx, *a.horizon_row)), 0.0, 1e-12);
    }
}

TEST(AttitudeTest, NoseDownCameraSeesHorizonAboveCentre) {
  const CameraAttitude a = AttitudeFromPlane(
      testing::TrueGroundInCamera(testing::CameraPose({0, 0, 2}, 0.2, 0.0)), testing::Camera640());
  EXPECT_GT(a.pitch_rad, 0.0);
  EXPECT_LT(*a.horizon_row, 239.5);
}

TEST(CameraUpTest, MountPitchGivesThatPitch) {
  const Eigen::Vector3d up = CameraUpDirection(20.0);
  const CameraAttitude a = AttitudeFromPlane(GroundPlane{up, 1.0}, testing::Camera640());
  EXPECT_NEAR(a.pitch_rad, 20.0 * M_PI / 180.0, 1e-12);
  EXPECT_TRUE(CameraUpDirection(0.0).isApprox(Eigen::Vector3d(0, -1, 0)));
}

}  // namespace
}  // namespace trailscope::ground_ransac
