// The one ground plane: n·X + d = 0 in camera coordinates, n up.
#include "trailscope/types/ground_plane.h"

#include <gtest/gtest.h>

namespace trailscope {
namespace {

TEST(GroundPlane, DefaultIsALevelCameraAndHeightsArePositiveAbove) {
  const GroundPlane level;
  EXPECT_EQ(level.n, Eigen::Vector3d(0, -1, 0));  // up is -y in camera axes
  EXPECT_EQ(level.d, 0);
  // A camera 1.5 above flat ground: the ground is at y = +1.5 (below), a point at y = 0.5 is 1.0
  // above it, one at y = 2 is 0.5 below.
  const GroundPlane g{Eigen::Vector3d(0, -1, 0), 1.5};
  EXPECT_DOUBLE_EQ(g.SignedHeight({0.3, 1.5, 7}), 0.0);
  EXPECT_DOUBLE_EQ(g.SignedHeight({0, 0.5, 3}), 1.0);
  EXPECT_DOUBLE_EQ(g.SignedHeight({0, 2.0, 3}), -0.5);
  EXPECT_DOUBLE_EQ(g.SignedHeight(Eigen::Vector3d::Zero()), 1.5);  // the camera's height
}

}  // namespace
}  // namespace trailscope
