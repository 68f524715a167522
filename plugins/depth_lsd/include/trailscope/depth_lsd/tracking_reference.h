// What the tracker needs from a keyframe, precomputed once per depth-map revision: per pyramid
// level the list of semi-dense points (3-D position in the keyframe, intensity, inverse depth and
// its variance) and the inverse-depth images used by keyframe-to-keyframe Sim(3) alignment.
// Immutable once built, so a mapping thread can publish a new one while tracking reads the old.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "trailscope/depth_lsd/depth_map.h"
#include "trailscope/depth_lsd/image_pyramid.h"
#include "trailscope/depth_lsd/intrinsics.h"
#include "trailscope/depth_lsd/options.h"

namespace trailscope::depth_lsd {

struct ReferencePoint {
  float x, y, z;    // keyframe coordinates, z = 1/idepth
  float intensity;  // keyframe intensity at this level
  float idepth, var;
};

// The same points as parallel arrays (structure of arrays), for the tracker's vectorised passes.
struct ReferencePointArrays {
  std::vector<float> x, y, z, intensity, var;
  size_t size() const { return x.size(); }
};

struct TrackingReference {
  int keyframe_id = -1;
  PinholeCamera K;  // level 0
  std::array<std::vector<ReferencePoint>, kPyramidLevels> points;
  std::array<ReferencePointArrays, kPyramidLevels> arrays;  // = points, as arrays
  std::array<cv::Mat, kPyramidLevels> idepth;  // CV_32F, NaN = none (for Sim(3) depth residuals)
  std::array<cv::Mat, kPyramidLevels> var;
  std::array<cv::Mat, kPyramidLevels> igg;  // keyframe image+gradients (shared, not copied)
};

// Builds the reference from the keyframe image pyramid and its (regularised) depth map. Coarser
// levels combine 2x2 blocks of valid inverse depths by inverse-variance weighting.
std::shared_ptr<const TrackingReference> BuildTrackingReference(int keyframe_id,
                                                                const PinholeCamera& K,
                                                                const ImagePyramid& keyframe,
                                                                const DepthMap& depth,
                                                                int finest_level);

}  // namespace trailscope::depth_lsd
