#include "trailscope/eval/principal_axis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace trailscope::eval {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Second moment of a unit square about its centre: ∫_{-1/2}^{1/2} x² dx.
constexpr double kPixelVariance = 1.0 / 12.0;

}  // namespace

double WrapAxisAngle(double angle_rad) {
  double a = std::fmod(angle_rad, kPi);  // (−π, π)
  if (a <= -kPi / 2) a += kPi;
  if (a > kPi / 2) a -= kPi;
  return a;
}

double AxisAngleDifference(double a_rad, double b_rad) {
  double d = std::fabs(std::fmod(a_rad - b_rad, kPi));  // [0, π)
  return d > kPi / 2 ? kPi - d : d;
}

PrincipalAxis ComputePrincipalAxis(const cv::Mat& mask) {
  if (mask.empty() || mask.type() != CV_8UC1) {
    throw std::invalid_argument("ComputePrincipalAxis: mask must be a non-empty CV_8UC1 image");
  }
  // Accumulate relative to the image centre to keep the sums well conditioned.
  const double u0 = 0.5 * (mask.cols - 1);
  const double v0 = 0.5 * (mask.rows - 1);
  double n = 0, su = 0, sv = 0, suu = 0, svv = 0, suv = 0;
  for (int v = 0; v < mask.rows; ++v) {
    const uchar* row = mask.ptr<uchar>(v);
    const double dv = v - v0;
    for (int u = 0; u < mask.cols; ++u) {
      if (!row[u]) continue;
      const double du = u - u0;
      n += 1;
      su += du;
      sv += dv;
      suu += du * du;
      svv += dv * dv;
      suv += du * dv;
    }
  }
  PrincipalAxis out;
  out.pixel_count = static_cast<int>(n);
  if (n == 0) return out;
  out.valid = true;
  const double mu = su / n, mv = sv / n;
  out.centroid_u = mu + u0;
  out.centroid_v = mv + v0;
  const double cuu = suu / n - mu * mu + kPixelVariance;
  const double cvv = svv / n - mv * mv + kPixelVariance;
  const double cuv = suv / n - mu * mv;
  // Closed-form eigen decomposition of the symmetric 2×2 covariance.
  const double mean = 0.5 * (cuu + cvv);
  const double radius = std::hypot(0.5 * (cuu - cvv), cuv);
  const double lambda_major = mean + radius;
  const double lambda_minor = std::max(mean - radius, 0.0);
  out.major_std = std::sqrt(lambda_major);
  out.minor_std = std::sqrt(lambda_minor);
  out.axis_ratio =
      out.minor_std > 0 ? out.major_std / out.minor_std : std::numeric_limits<double>::infinity();
  // Major axis angle θ from +u towards +v; its vector is (cos θ, sin θ) in (u, v).
  const double theta = 0.5 * std::atan2(2.0 * cuv, cuu - cvv);
  // conventions.md angle: from −v towards +u, i.e. atan2(u-component, −v-component).
  out.direction_rad = WrapAxisAngle(std::atan2(std::cos(theta), -std::sin(theta)));
  return out;
}

}  // namespace trailscope::eval
