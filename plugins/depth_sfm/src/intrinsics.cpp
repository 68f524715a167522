#include "trailscope/depth_sfm/intrinsics.h"

#include <cmath>

namespace trailscope::depth_sfm {

double AngularThreshold(const PinholeCamera& camera, double pixels) {
  // OpenGV scores a correspondence by 1 - f·f_model (cosine of the angle between bearing vectors);
  // a pixel error e at focal f is the angle atan(e / f).
  const double f = 0.5 * (camera.fx + camera.fy);
  return 1.0 - std::cos(std::atan(pixels / f));
}

}  // namespace trailscope::depth_sfm
