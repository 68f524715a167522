// The rectified camera (trailscope/types/pinhole_camera.h) per pyramid level, and what depth_lsd
// needs of it.
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>

#include "trailscope/types/pinhole_camera.h"

namespace trailscope::depth_lsd {

// The camera of pyramid level `level` made by 2x2 averaging: a level-(l+1) pixel centre sits at
// 2u + 0.5 on level l, hence c' = (c + 0.5)/2 − 0.5 and f' = f/2.
inline PinholeCamera AtLevel(const PinholeCamera& camera, int level) {
  PinholeCamera k = camera;
  for (int l = 0; l < level; ++l) {
    k.fx *= 0.5, k.fy *= 0.5;
    k.cx = (k.cx + 0.5) * 0.5 - 0.5, k.cy = (k.cy + 0.5) * 0.5 - 0.5;
    k.width /= 2, k.height /= 2;
  }
  return k;
}

// False, with the reason in *why (when not null), when depth_lsd cannot work in the camera: the
// sides must be multiples of 16 (see algorithms.md), the focal lengths in the camera's declared
// range (PinholeCamera::kMinFocalPerSide..kMaxFocalPerSide x the larger side; the core computes in
// float, where fx = 1e200 is inf and the epipolar geometry NaN), the principal point finite and
// within half an image of it. The messages keep the name the options had ("lsd::Intrinsics").
inline bool IsUsableByLsd(const PinholeCamera& camera, std::string* why) {
  const auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  const int w = camera.width, h = camera.height;
  const double side = std::max(w, h);
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  std::string reason;
  if (w <= 0 || h <= 0 || w % 16 != 0 || h % 16 != 0)
    reason = "lsd::Intrinsics: width and height must be positive multiples of 16, got " + size;
  else if (!(camera.fx > 0 && camera.fy > 0))
    reason = "lsd::Intrinsics: fx, fy must be > 0";
  else if (!camera.FocalInDeclaredRange())
    reason = "lsd::Intrinsics: fx=" + number(camera.fx) + " fy=" + number(camera.fy) + " outside " +
             number(PinholeCamera::kMinFocalPerSide * side) + " to " +
             number(PinholeCamera::kMaxFocalPerSide * side) + " pixels for a " + size + " image";
  else if (!(camera.cx >= -0.5 * w && camera.cx <= 1.5 * w && camera.cy >= -0.5 * h &&
             camera.cy <= 1.5 * h))
    reason = "lsd::Intrinsics: principal point (" + number(camera.cx) + ", " + number(camera.cy) +
             ") is not finite or far outside the " + size + " image";
  if (!reason.empty() && why) *why = reason;
  return reason.empty();
}

}  // namespace trailscope::depth_lsd
