#include "trailscope/depth_lsd/lie.h"

#include <cmath>

namespace trailscope::depth_lsd {
namespace {
// Below this angle / log-scale the closed forms switch to their Taylor expansions.
constexpr double kSmall = 1e-6;
}  // namespace

Mat3 Hat(const Vec3& w) {
  Mat3 m;
  m << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return m;
}

Eigen::Quaterniond So3Exp(const Vec3& w) {
  const double theta = w.norm();
  if (theta < kSmall) {
    // q ≈ (1, w/2), renormalised; second-order accurate.
    Eigen::Quaterniond q(1.0 - theta * theta / 8.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z());
    return q.normalized();
  }
  const double half = 0.5 * theta;
  const Vec3 axis = w / theta;
  const double s = std::sin(half);
  return Eigen::Quaterniond(std::cos(half), s * axis.x(), s * axis.y(), s * axis.z());
}

Vec3 So3Log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // same rotation, angle in [0, π]
  const Vec3 v = q.vec();
  const double sn = v.norm();
  if (sn < kSmall) return 2.0 * v / q.w();  // θ ≈ 2·|v|
  const double theta = 2.0 * std::atan2(sn, q.w());
  return theta * v / sn;
}

namespace {
// V(ω) = I + (1 − cos θ)/θ²·W + (θ − sin θ)/θ³·W², the SE(3) left Jacobian of SO(3).
Mat3 SE3V(const Vec3& w) {
  const double theta = w.norm();
  const Mat3 W = Hat(w);
  double a, b;
  if (theta < 1e-4) {
    a = 0.5 - theta * theta / 24.0;
    b = 1.0 / 6.0 - theta * theta / 120.0;
  } else {
    a = (1.0 - std::cos(theta)) / (theta * theta);
    b = (theta - std::sin(theta)) / (theta * theta * theta);
  }
  return Mat3::Identity() + a * W + b * W * W;
}

// Sim(3): W(σ, ω) = ∫₀¹ e^{στ} exp(τ[ω]x) dτ = c0·I + c1·[ω]x + c2·[ω]x², evaluated in closed form
// (integrals of e^{στ}·sin θτ and e^{στ}·cos θτ), with Taylor limits for small σ and/or θ.
Mat3 Sim3W(const Vec3& w, double sigma) {
  const double theta = w.norm();
  const Mat3 W = Hat(w);
  const double th2 = theta * theta;
  const bool small_s = std::abs(sigma) < 1e-5;
  const bool small_t = theta < 1e-4;
  double c0, c1, c2;
  if (small_s) {
    c0 = 1.0 + 0.5 * sigma;
  } else {
    c0 = std::expm1(sigma) / sigma;
  }
  if (small_t) {
    if (small_s) {
      c1 = 0.5 + sigma / 3.0;
      c2 = 1.0 / 6.0 + sigma / 8.0;
    } else {
      const double es = std::exp(sigma);
      c1 = ((sigma - 1.0) * es + 1.0) / (sigma * sigma);  // ∫ τ e^{στ}
      c2 = (es * (sigma * sigma - 2.0 * sigma + 2.0) - 2.0) /
           (2.0 * sigma * sigma * sigma);  // ∫ τ²/2 e^{στ}
    }
  } else if (small_s) {
    c1 = (1.0 - std::cos(theta)) / th2;
    c2 = (theta - std::sin(theta)) / (th2 * theta);
  } else {
    const double es = std::exp(sigma);
    const double den = sigma * sigma + th2;
    const double int_sin = (es * (sigma * std::sin(theta) - theta * std::cos(theta)) + theta) / den;
    const double int_cos = (es * (sigma * std::cos(theta) + theta * std::sin(theta)) - sigma) / den;
    c1 = int_sin / theta;
    c2 = (c0 - int_cos) / th2;
  }
  return c0 * Mat3::Identity() + c1 * W + c2 * W * W;
}
}  // namespace

SE3 SE3::Exp(const Vec6& xi) {
  const Vec3 nu = xi.head<3>(), w = xi.tail<3>();
  return SE3(So3Exp(w), SE3V(w) * nu);
}

Vec6 SE3::Log() const {
  const Vec3 w = So3Log(q_);
  Vec6 xi;
  xi.head<3>() = SE3V(w).inverse() * t_;
  xi.tail<3>() = w;
  return xi;
}

Eigen::Matrix4d SE3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation();
  m.topRightCorner<3, 1>() = t_;
  return m;
}

Sim3 Sim3::Exp(const Vec7& xi) {
  const Vec3 nu = xi.head<3>(), w = xi.segment<3>(3);
  const double sigma = xi(6);
  return Sim3(So3Exp(w), Sim3W(w, sigma) * nu, std::exp(sigma));
}

Vec7 Sim3::Log() const {
  const Vec3 w = So3Log(q_);
  const double sigma = std::log(s_);
  Vec7 xi;
  xi.head<3>() = Sim3W(w, sigma).inverse() * t_;
  xi.segment<3>(3) = w;
  xi(6) = sigma;
  return xi;
}

Eigen::Matrix4d Sim3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = s_ * rotation();
  m.topRightCorner<3, 1>() = t_;
  return m;
}

Eigen::Matrix<double, 3, 6> PointJacobianSE3(const Vec3& p) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -Hat(p);
  return J;
}

Eigen::Matrix<double, 3, 7> PointJacobianSim3(const Vec3& p) {
  Eigen::Matrix<double, 3, 7> J;
  J.leftCols<3>().setIdentity();
  J.block<3, 3>(0, 3) = -Hat(p);
  J.col(6) = p;
  return J;
}

}  // namespace trailscope::depth_lsd
