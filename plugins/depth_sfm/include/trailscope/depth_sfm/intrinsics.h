// What the sparse SfM core needs of the camera (trailscope/types/pinhole_camera.h) beyond its
// pixel <-> bearing maps.
#pragma once

#include "trailscope/types/pinhole_camera.h"

namespace trailscope::depth_sfm {

// A pixel error converted to the angular threshold OpenGV's sample-consensus problems use:
// 1 - cos(angle) between bearing vectors (OpenGV's documented reprojection criterion).
double AngularThreshold(const PinholeCamera& camera, double pixels);

}  // namespace trailscope::depth_sfm
