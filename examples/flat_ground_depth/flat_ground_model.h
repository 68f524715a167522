// The flat-ground depth model, free of the framework: a camera at a known height above a flat,
// level ground, pitched down by a known angle, sees the ground at a depth that depends on the pixel
// row only. No image is read and nothing is tracked; it is the smallest depth a ground stage can
// use.
#pragma once

#include <trailscope/types/pinhole_camera.h>

#include <opencv2/core.hpp>
#include <string>

namespace flat_ground_depth {

struct FlatGroundModel {
  double camera_height_m = 2.5;  // above the ground (trailsim's default flight)
  double pitch_deg = 24.0;       // below the horizontal, nose down (trailsim's default flight)
  double max_depth_m = 30.0;     // farther ground (towards the horizon) is left without depth

  // False, with the reason, for values the model cannot use.
  bool IsValid(std::string* why) const;
};

// Inverse depth (1/m along the optical axis, CV_32F at the camera's size) of the flat ground for
// every pixel whose ray meets it nearer than max_depth_m; NaN (no estimate) elsewhere: the sky, the
// horizon, and everything above the ground, which the model cannot see.
cv::Mat FlatGroundInverseDepth(const FlatGroundModel& model,
                               const trailscope::PinholeCamera& camera);

}  // namespace flat_ground_depth
