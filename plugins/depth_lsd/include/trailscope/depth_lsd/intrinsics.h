// Pinhole intrinsics of the rectified camera and their per-pyramid-level versions.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace trailscope::depth_lsd {

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels; (0, 0) is the centre of the top-left pixel
  int width = 0, height = 0;

  // Intrinsics of pyramid level `level` made by 2x2 averaging: a level-(l+1) pixel centre sits at
  // 2u + 0.5 on level l, hence c' = (c + 0.5)/2 − 0.5 and f' = f/2.
  Intrinsics AtLevel(int level) const {
    Intrinsics k = *this;
    for (int l = 0; l < level; ++l) {
      k.fx *= 0.5, k.fy *= 0.5;
      k.cx = (k.cx + 0.5) * 0.5 - 0.5, k.cy = (k.cy + 0.5) * 0.5 - 0.5;
      k.width /= 2, k.height /= 2;
    }
    return k;
  }

  // The declared range (the camera file's plausibility bounds, trailscope::CameraModel::check):
  // focal lengths within [kMinFocalPerSide, kMaxFocalPerSide] x the larger side, a field of view
  // between ~0.6 and ~160 degrees. The core computes in float: fx = 1e200 is inf there, and its
  // epipolar geometry NaN.
  static constexpr double kMinFocalPerSide = 0.1, kMaxFocalPerSide = 100;

  // False, with the reason in *why (when not null), when not usable: sizes must be multiples of 16
  // (see algorithms.md), focal lengths in the declared range, the principal point finite and
  // within half an image of it.
  bool IsValid(std::string* why) const {
    std::string reason;
    const double side = std::max(width, height);
    if (width <= 0 || height <= 0 || width % 16 != 0 || height % 16 != 0)
      reason = "lsd::Intrinsics: width and height must be positive multiples of 16, got " +
               std::to_string(width) + "x" + std::to_string(height);
    else if (!(fx > 0 && fy > 0))
      reason = "lsd::Intrinsics: fx, fy must be > 0";
    else if (!(fx >= kMinFocalPerSide * side && fx <= kMaxFocalPerSide * side &&
               fy >= kMinFocalPerSide * side && fy <= kMaxFocalPerSide * side))
      reason = "lsd::Intrinsics: fx=" + Number(fx) + " fy=" + Number(fy) + " outside " +
               Number(kMinFocalPerSide * side) + " to " + Number(kMaxFocalPerSide * side) +
               " pixels for a " + std::to_string(width) + "x" + std::to_string(height) + " image";
    else if (!(cx >= -0.5 * width && cx <= 1.5 * width && cy >= -0.5 * height &&
               cy <= 1.5 * height))
      reason = "lsd::Intrinsics: principal point (" + Number(cx) + ", " + Number(cy) +
               ") is not finite or far outside the " + std::to_string(width) + "x" +
               std::to_string(height) + " image";
    if (!reason.empty() && why) *why = reason;
    return reason.empty();
  }

 private:
  static std::string Number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
};

}  // namespace trailscope::depth_lsd
