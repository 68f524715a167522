// The keyframe as ground_ransac sees it: a framework-free view the node adapter fills from the
// SDK's Keyframe packet (or a test, or trailsim, fills directly).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "trailscope/ground_ransac/geometry.h"
#include "trailscope/types/depth_density.h"

namespace trailscope::ground_ransac {

struct KeyframeView {
  int64_t id = 0;    // keyframe id of the depth source (increasing with time)
  int revision = 0;  // depth keeps improving; a higher revision replaces a lower one
  DepthDensity density = DepthDensity::kSemiDense;
  cv::Mat inverse_depth;  // CV_32F, height x width; NaN (or <= 0, or Inf) = no estimate
  cv::Mat variance;       // CV_32F variance of the inverse depth; empty = unknown (all accepted),
                          // NaN or negative at a pixel with depth = that pixel is rejected
  PinholeCamera camera;   // intrinsics of the image the maps belong to
  Similarity3 T_world_cam;

  // False, with the problem (types, sizes, intrinsics, pose) in *why when not null.
  bool IsValid(std::string* why) const;
};

}  // namespace trailscope::ground_ransac
