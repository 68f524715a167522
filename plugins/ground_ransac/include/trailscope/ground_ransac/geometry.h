// Camera, pose and ground-plane geometry shared by every ground_ransac unit (no PCL here).
// Axes and sign conventions are those of shared/design/conventions.md:
//   camera: x right, y down, z forward; pixel (u, v) = (column, row), (0, 0) = centre of top-left
//   pixel; T_world_cam maps camera coordinates to world: X_w = s·R·X_c + t (a similarity: monocular
//   maps have an unknown scale that SLAM folds into the pose); ground plane n·X + d = 0 in camera
//   coordinates, n unit and pointing UP, d > 0 the camera height.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "trailscope/types/ground_plane.h"
#include "trailscope/types/pinhole_camera.h"

namespace trailscope::ground_ransac {

// A similarity transform X' = scale·rotation·X + translation (Sim(3)).
struct Similarity3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;

  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const {
    return scale * (rotation * x) + translation;
  }
  // (a*b)(x) = a(b(x)).
  Similarity3 operator*(const Similarity3& b) const;
  Similarity3 Inverse() const;
  // True when scale > 0 and finite, the entries finite and rotation orthonormal with det +1;
  // otherwise false with the reason in *why (when not null).
  bool IsValid(std::string* why) const;
};

// The same plane expressed in another frame: X_new = T·X_old (T a similarity).
GroundPlane Transformed(const GroundPlane& plane, const Similarity3& T_new_old);

// Camera attitude with respect to a ground plane (conventions.md).
struct CameraAttitude {
  double pitch_rad = 0.0;  // β = asin(−n_z): positive when the camera looks down.
  double roll_rad = 0.0;   // ρ = atan2(n_x, −n_y): positive when up leans towards image +x.
  // The row v where the ray through (cx, v) is parallel to the plane, n·K⁻¹(cx, v, 1) = 0; may lie
  // outside the image; empty when the optical axis column is parallel to the plane (n_y = 0).
  std::optional<double> horizon_row;
};

CameraAttitude AttitudeFromPlane(const GroundPlane& plane, const PinholeCamera& camera);

// The expected up direction in camera coordinates: −y for a level camera; for a camera mounted
// nose-down by mount_pitch_deg = a, the world's up seen from the camera is (0, −cos a, −sin a),
// which is exactly the plane normal of pitch β = a (conventions.md: β = asin(−n_z)).
Eigen::Vector3d CameraUpDirection(double mount_pitch_deg);

}  // namespace trailscope::ground_ransac
