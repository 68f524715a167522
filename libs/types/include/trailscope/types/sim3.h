// Sim3: a similarity transform T_a_b (maps b-coordinates to a): x_a = s·R·x_b + t.
// Monocular maps have an unknown scale, so poses carry one; rigid sources leave s = 1.
// The SDK's packets carry it (trailscope/pose.h includes this header), so its member names are the
// SDK's (lower case); the cores and eval use the same type for poses (docs/conventions.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace trailscope {

struct Sim3 {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // rotation, unit
  Eigen::Vector3d t = Eigen::Vector3d::Zero();            // translation
  double s = 1.0;                                         // scale

  Sim3() = default;
  // Normalises the rotation; assign q directly to keep a quaternion as it is.
  Sim3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation, double scale = 1.0)
      : q(rotation.normalized()), t(translation), s(scale) {}

  Eigen::Matrix3d rotation() const { return q.toRotationMatrix(); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return s * (q * x) + t; }
  Sim3 operator*(const Sim3& o) const { return Sim3(q * o.q, s * (q * o.t) + t, s * o.s); }
  Sim3 inverse() const {
    const Eigen::Quaterniond qi = q.conjugate();
    return Sim3(qi, -(qi * t) / s, 1.0 / s);
  }
  Eigen::Matrix4d matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    m.topLeftCorner<3, 3>() = s * rotation();
    m.topRightCorner<3, 1>() = t;
    return m;
  }
};

}  // namespace trailscope
