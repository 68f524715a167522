// The height of the ground near each point, for telling obstacles from ground that is not flat.
//
// The paper measures an obstacle's height above the one RANSAC plane. Ground that undulates (a
// crest 0.25 m above the plane ten metres ahead) or bends then rises above that plane by more
// than the obstacle margin and is marked as an obstacle — on trailsim's `slope` a band across the
// trail in most frames (plugins/ground_ransac/README.md). Measured instead above the local
// ground: the heights above the plane are binned in a grid of square cells on the plane, and a
// point's reference is a low quantile of the heights in its cell and the 8 around it (an elevation
// grid, the idea of the cell-wise height test of Stanley's laser obstacle detector, Thrun et al.,
// J. Field Robotics 2006). A bush or trunk inside such a neighbourhood stands on ground that is
// also in it, so its reference stays at that ground's height. The reference only rises above the
// plane (a point below the plane is no obstacle by either rule, and a lowered reference would turn
// depth noise into obstacles), and by at most max_offset, so that a neighbourhood filled by one
// large obstacle cannot lift it further.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "trailscope/ground_ransac/geometry.h"

namespace trailscope::ground_ransac {

struct LocalGroundOptions {
  double cell = 0.1;        // side of a grid cell on the plane (segmenter units)
  double quantile = 0.25;   // of the heights in the 3x3 cells around a point's cell
  int min_points = 10;      // fewer points in the 3x3 cells: the plane itself is the reference
  double max_offset = 0.1;  // the reference rises at most this above the plane (segmenter units)

  bool IsValid(std::string* why) const;
};

// For each point, the height of the local ground above `plane`, in [0, max_offset] (0 where there
// are too few points around it). `heights[i]` is points[i]'s signed height above the plane (passed
// in because the caller has it already). Deterministic: no dependence on the order of the points
// beyond ties between equal heights, which give equal quantiles.
std::vector<float> LocalGroundHeights(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<float>& heights, const GroundPlane& plane,
                                      const LocalGroundOptions& options);

}  // namespace trailscope::ground_ransac
