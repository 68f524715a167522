// An ideal pinhole camera (no distortion) of an image width x height pixels: the intrinsics every
// core works in (the frame source undistorts; the SDK's CameraModel adds the distortion and gives
// its pinhole()). OpenCV axes: u column, v row, (0, 0) the centre of the top-left pixel; camera x
// right, y down, z forward. There is no default camera: a value-initialised one is all zeros and
// not valid (trailsim::camera_for_size() gives the simulator's). Axes: docs/conventions.md.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <string>

namespace trailscope {

struct PinholeCamera {
  double fx = 0, fy = 0;  // focal lengths in pixels
  double cx = 0, cy = 0;  // principal point in pixels
  int width = 0, height = 0;

  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
  // Pixel of a camera point with z > 0 (no bounds check; the caller checks cheirality).
  Eigen::Vector2d Project(const Eigen::Vector3d& x) const {
    return {fx * x.x() / x.z() + cx, fy * x.y() / x.z() + cy};
  }
  // K⁻¹(u, v, 1): the ray through a pixel, with z = 1.
  Eigen::Vector3d Ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
  // The same ray with unit norm (the bearing vector of OpenGV's solvers).
  Eigen::Vector3d Bearing(double u, double v) const { return Ray(u, v).normalized(); }

  // The declared range, the camera file's plausibility bounds (CameraModel::check): focal lengths
  // within [kMinFocalPerSide, kMaxFocalPerSide] x the larger side, a field of view between ~0.6 and
  // ~160 degrees. Beyond it the cores' float arithmetic overflows (fx = 1e200 is inf in float).
  static constexpr double kMinFocalPerSide = 0.1, kMaxFocalPerSide = 100;

  // True when fx, fy > 0, the size positive, the focal lengths in the declared range and the
  // principal point finite; otherwise false with the reason, naming the values, in *why (when not
  // null).
  bool IsValid(std::string* why) const {
    std::string reason;
    const double side = std::max(width, height);
    if (!(fx > 0 && fy > 0)) {
      reason = "fx, fy must be > 0";
    } else if (width <= 0 || height <= 0) {
      reason = "width and height must be > 0";
    } else if (!FocalInDeclaredRange()) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "fx=%g fy=%g outside %g to %g pixels for a %dx%d image", fx,
                    fy, kMinFocalPerSide * side, kMaxFocalPerSide * side, width, height);
      reason = buf;
    } else if (!(std::isfinite(cx) && std::isfinite(cy))) {
      reason = "cx, cy must be finite";
    }
    if (!reason.empty() && why) *why = reason;
    return reason.empty();
  }
  // fx and fy within the declared range of the larger side (false for NaN).
  bool FocalInDeclaredRange() const {
    const double side = std::max(width, height);
    return fx >= kMinFocalPerSide * side && fx <= kMaxFocalPerSide * side &&
           fy >= kMinFocalPerSide * side && fy <= kMaxFocalPerSide * side;
  }
};

}  // namespace trailscope
