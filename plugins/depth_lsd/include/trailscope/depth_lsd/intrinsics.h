// Pinhole intrinsics of the rectified camera and their per-pyramid-level versions.
#pragma once

#include <Eigen/Core>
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

  // False, with the reason in *why (when not null), when not usable (sizes must be multiples of
  // 16, see algorithms.md).
  bool IsValid(std::string* why) const {
    std::string reason;
    if (!(fx > 0 && fy > 0))
      reason = "lsd::Intrinsics: fx, fy must be > 0";
    else if (width <= 0 || height <= 0 || width % 16 != 0 || height % 16 != 0)
      reason = "lsd::Intrinsics: width and height must be positive multiples of 16, got " +
               std::to_string(width) + "x" + std::to_string(height);
    if (!reason.empty() && why) *why = reason;
    return reason.empty();
  }
};

}  // namespace trailscope::depth_lsd
