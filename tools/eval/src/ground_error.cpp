#include "trailscope/eval/ground_error.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d Unit(const Eigen::Vector3d& n) {
  const double norm = n.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) {
    throw std::invalid_argument("ground error: plane normal must be finite and non-zero");
  }
  return n / norm;
}

double WrapPi(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [−π, π]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace

double PitchFromNormal(const Eigen::Vector3d& n) {
  return std::asin(std::clamp(-Unit(n).z(), -1.0, 1.0));
}

double RollFromNormal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d u = Unit(n);
  return std::atan2(u.x(), -u.y());
}

GroundError CompareGroundPlanes(const Eigen::Vector3d& n_estimated,
                                const Eigen::Vector3d& n_ground_truth) {
  const Eigen::Vector3d a = Unit(n_estimated), b = Unit(n_ground_truth);
  GroundError e;
  // atan2(|a×b|, a·b) is accurate for small and large angles alike (acos is not near 0).
  e.normal_angle_rad = std::atan2(a.cross(b).norm(), a.dot(b));
  e.pitch_error_rad = PitchFromNormal(a) - PitchFromNormal(b);
  e.roll_error_rad = WrapPi(RollFromNormal(a) - RollFromNormal(b));
  e.abs_pitch_error_rad = std::fabs(e.pitch_error_rad);
  e.abs_roll_error_rad = std::fabs(e.roll_error_rad);
  return e;
}

}  // namespace trailscope::eval
