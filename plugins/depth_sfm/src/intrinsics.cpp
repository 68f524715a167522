#include "trailscope/depth_sfm/intrinsics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace trailscope::depth_sfm {

bool Intrinsics::IsValid(std::string* error) const {
  auto fail = [&](const std::string& msg) {
    if (error) *error = "Intrinsics: " + msg;
    return false;
  };
  if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy)))
    return fail("fx, fy must be > 0");
  if (!(std::isfinite(cx) && std::isfinite(cy))) return fail("cx, cy must be finite");
  if (width <= 0 || height <= 0) return fail("width and height must be > 0");
  // The declared range, the camera file's plausibility bounds (trailscope::CameraModel::check).
  const double side = std::max(width, height);
  if (!(fx >= kMinFocalPerSide * side && fx <= kMaxFocalPerSide * side &&
        fy >= kMinFocalPerSide * side && fy <= kMaxFocalPerSide * side)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "fx=%g fy=%g outside %g to %g pixels for a %dx%d image", fx, fy,
                  kMinFocalPerSide * side, kMaxFocalPerSide * side, width, height);
    return fail(buf);
  }
  return true;
}

double Intrinsics::AngularThreshold(double pixels) const {
  // OpenGV scores a correspondence by 1 - f·f_model (cosine of the angle between bearing vectors);
  // a pixel error e at focal f is the angle atan(e / f).
  const double f = 0.5 * (fx + fy);
  return 1.0 - std::cos(std::atan(pixels / f));
}

}  // namespace trailscope::depth_sfm
