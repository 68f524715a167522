// Small SO(3) / SE(3) / Sim(3) Lie-group helpers (exp, log, composition, point Jacobians), written
// from the standard closed forms (e.g. Strasdat, "Local accuracy and global consistency for
// efficient visual SLAM", PhD thesis 2012, ch. 2; Eade, "Lie groups for computer vision"). No
// Sophus.
//
// Tangent ordering: SE(3) ξ = (ν, ω) — translation part first, then rotation;
// Sim(3) ξ = (ν, ω, σ) with scale s = exp(σ). Increments are applied on the LEFT: T ← exp(ξ)·T.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace trailscope::depth_lsd {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

// Skew-symmetric matrix [w]x with [w]x·v = w × v.
Mat3 Hat(const Vec3& w);

// Rodrigues: exp of a rotation vector, and its inverse (angle in [0, π]).
Eigen::Quaterniond So3Exp(const Vec3& w);
Vec3 So3Log(const Eigen::Quaterniond& q);

// Rigid transform X' = R·X + t.
class SE3 {
 public:
  SE3() : q_(Eigen::Quaterniond::Identity()), t_(Vec3::Zero()) {}
  SE3(const Eigen::Quaterniond& q, const Vec3& t) : q_(q.normalized()), t_(t) {}
  SE3(const Mat3& R, const Vec3& t) : q_(Eigen::Quaterniond(R).normalized()), t_(t) {}

  static SE3 Exp(const Vec6& xi);
  Vec6 Log() const;

  SE3 operator*(const SE3& o) const { return SE3(q_ * o.q_, q_ * o.t_ + t_); }
  Vec3 operator*(const Vec3& p) const { return q_ * p + t_; }
  SE3 Inverse() const {
    const Eigen::Quaterniond qi = q_.conjugate();
    return SE3(qi, -(qi * t_));
  }

  const Eigen::Quaterniond& quaternion() const { return q_; }
  Mat3 rotation() const { return q_.toRotationMatrix(); }
  const Vec3& translation() const { return t_; }
  Vec3& translation() { return t_; }
  Eigen::Matrix4d Matrix() const;

 private:
  Eigen::Quaterniond q_;
  Vec3 t_;
};

// Similarity X' = s·R·X + t (s > 0).
class Sim3 {
 public:
  Sim3() : q_(Eigen::Quaterniond::Identity()), t_(Vec3::Zero()), s_(1.0) {}
  Sim3(const Eigen::Quaterniond& q, const Vec3& t, double s) : q_(q.normalized()), t_(t), s_(s) {}
  explicit Sim3(const SE3& T) : q_(T.quaternion()), t_(T.translation()), s_(1.0) {}

  static Sim3 Exp(const Vec7& xi);
  Vec7 Log() const;

  Sim3 operator*(const Sim3& o) const { return Sim3(q_ * o.q_, s_ * (q_ * o.t_) + t_, s_ * o.s_); }
  Vec3 operator*(const Vec3& p) const { return s_ * (q_ * p) + t_; }
  Sim3 Inverse() const {
    const Eigen::Quaterniond qi = q_.conjugate();
    return Sim3(qi, -(qi * t_) / s_, 1.0 / s_);
  }

  const Eigen::Quaterniond& quaternion() const { return q_; }
  Mat3 rotation() const { return q_.toRotationMatrix(); }
  const Vec3& translation() const { return t_; }
  double scale() const { return s_; }
  void set_scale(double s) { s_ = s; }
  void set_translation(const Vec3& t) { t_ = t; }
  // The rigid part (drops the scale).
  SE3 Rigid() const { return SE3(q_, t_); }
  Eigen::Matrix4d Matrix() const;

 private:
  Eigen::Quaterniond q_;
  Vec3 t_;
  double s_;
};

// d(exp(ξ)·p)/dξ at ξ = 0 for a point p (already transformed): [I, −[p]x].
Eigen::Matrix<double, 3, 6> PointJacobianSE3(const Vec3& p);
// d(exp(ξ)·p)/dξ at ξ = 0 for Sim(3): [I, −[p]x, p].
Eigen::Matrix<double, 3, 7> PointJacobianSim3(const Vec3& p);

}  // namespace trailscope::depth_lsd
