// The ground plane in camera coordinates (docs/conventions.md: x right, y down, z forward):
// n·X + d = 0 with n unit and pointing up, so d > 0 is the camera's height above it (in the map's
// units). ground_ransac estimates it, trailsim gives the true one, the GroundEstimate packet
// carries it and frames.jsonl records it.
#pragma once

#include <Eigen/Core>

namespace trailscope {

struct GroundPlane {
  Eigen::Vector3d n = Eigen::Vector3d(0, -1, 0);  // unit, up: a level camera's is (0, -1, 0)
  double d = 0;

  // Positive on the side n points to (above the ground).
  double SignedHeight(const Eigen::Vector3d& x) const { return n.dot(x) + d; }
};

}  // namespace trailscope
