#include "trailscope/ground_ransac/geometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace trailscope::ground_ransac {

Similarity3 Similarity3::operator*(const Similarity3& b) const {
  // a(b(x)) = sa·Ra·(sb·Rb·x + tb) + ta.
  Similarity3 out;
  out.rotation = rotation * b.rotation;
  out.scale = scale * b.scale;
  out.translation = scale * (rotation * b.translation) + translation;
  return out;
}

Similarity3 Similarity3::Inverse() const {
  // x = Rᵀ(y − t)/s.
  Similarity3 out;
  out.rotation = rotation.transpose();
  out.scale = 1.0 / scale;
  out.translation = -(out.rotation * translation) / scale;
  return out;
}

bool Similarity3::IsValid(std::string* why) const {
  const double kTolerance = 1e-6;  // orthonormality slack for rotations parsed from text
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(scale > 0.0) || !std::isfinite(scale))
    return fail("similarity scale must be > 0 and finite");
  if (!rotation.allFinite() || !translation.allFinite()) return fail("pose has non-finite entries");
  if ((rotation * rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > kTolerance ||
      rotation.determinant() < 0.0)
    return fail("rotation is not a proper rotation matrix");
  return true;
}

GroundPlane Transformed(const GroundPlane& plane, const Similarity3& T) {
  // Points: y = s·R·x + t, so x = Rᵀ(y − t)/s; n·x + d = 0 ⇔ (R n)·(y − t)/s + d = 0
  // ⇔ (R n)·y + (s·d − (R n)·t) = 0 (the normal stays unit; d scales with s).
  GroundPlane out;
  out.n = T.rotation * plane.n;
  out.d = T.scale * plane.d - out.n.dot(T.translation);
  return out;
}

CameraAttitude AttitudeFromPlane(const GroundPlane& plane, const PinholeCamera& camera) {
  const Eigen::Vector3d& n = plane.n;
  CameraAttitude a;
  a.pitch_rad = std::asin(std::clamp(-n.z(), -1.0, 1.0));  // conventions.md
  a.roll_rad = std::atan2(n.x(), -n.y());
  // n·((cx − cx)/fx, (v − cy)/fy, 1) = n_y (v − cy)/fy + n_z = 0  ⇒  v = cy − fy·n_z/n_y.
  if (std::abs(n.y()) > 1e-12) a.horizon_row = camera.cy - camera.fy * n.z() / n.y();
  return a;
}

Eigen::Vector3d CameraUpDirection(double mount_pitch_deg) {
  const double a = mount_pitch_deg * M_PI / 180.0;
  return {0.0, -std::cos(a), -std::sin(a)};
}

}  // namespace trailscope::ground_ransac
