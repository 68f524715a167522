#include "flat_ground_model.h"

#include <cmath>
#include <limits>

namespace flat_ground_depth {

bool FlatGroundModel::IsValid(std::string* why) const {
  std::string reason;
  if (!(camera_height_m > 0)) reason = "camera_height_m must be > 0";
  if (!(pitch_deg > -90 && pitch_deg < 90)) reason = "pitch_deg must be in (-90, 90)";
  if (!(max_depth_m > 0)) reason = "max_depth_m must be > 0";
  if (!reason.empty() && why) *why = reason;
  return reason.empty();
}

cv::Mat FlatGroundInverseDepth(const FlatGroundModel& model,
                               const trailscope::PinholeCamera& camera) {
  // Camera axes: x right, y down, z forward. Pitched down by θ, the world's "down" is
  // (0, cos θ, sin θ) in the camera. The ground is the plane down·X = h, so the ray
  // r = K⁻¹(u, v, 1) (z = 1) meets it at depth z = h / (down·r), i.e. idepth = (down·r) / h; the
  // row alone sets down·r, since down has no x part.
  constexpr double kPi = 3.14159265358979323846;
  const double theta = model.pitch_deg * kPi / 180.0;
  const double down_y = std::cos(theta), down_z = std::sin(theta);
  const float kNoEstimate = std::numeric_limits<float>::quiet_NaN();
  cv::Mat idepth(camera.height, camera.width, CV_32F, cv::Scalar(kNoEstimate));
  for (int v = 0; v < camera.height; ++v) {
    const double down_dot_ray = down_y * (v - camera.cy) / camera.fy + down_z;
    const double inverse_depth = down_dot_ray / model.camera_height_m;
    if (inverse_depth >= 1.0 / model.max_depth_m)  // below the horizon and near enough
      idepth.row(v).setTo(static_cast<float>(inverse_depth));
  }
  return idepth;
}

}  // namespace flat_ground_depth
