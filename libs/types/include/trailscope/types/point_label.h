// The label of a 3-D point of a ground stage's cloud. The numbering is part of the plugin ABI (the
// SDK's PointCloud carries one byte a point, and the ROS bridge publishes that byte): never
// renumber, only append (docs/conventions.md, "Frames, time, packets").
#pragma once

#include <cstdint>

namespace trailscope {

enum class PointLabel : uint8_t {
  kUnlabelled = 0,  // no label; ground_ransac: kept, but neither ground nor obstacle (between the
                    // bands, or below the plane)
  kGround = 1,      // on the ground plane (ground_ransac: |height| < γ, the paper's inlier set)
  kObstacle = 2,    // above the ground by more than the obstacle threshold
  kFiltered = 3,    // removed before labelling (outlier filter, depth crop)
};

// "unlabelled", "ground", "obstacle", "filtered".
inline const char* ToString(PointLabel label) {
  switch (label) {
    case PointLabel::kUnlabelled:
      return "unlabelled";
    case PointLabel::kGround:
      return "ground";
    case PointLabel::kObstacle:
      return "obstacle";
    case PointLabel::kFiltered:
      return "filtered";
  }
  return "?";
}

}  // namespace trailscope
