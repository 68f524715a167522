// Two-view initialisation: relative pose from OpenGV's central 5-point solvers (Nister or
// Stewenius) inside OpenGV's sample-consensus RANSAC (CentralRelativePoseSacProblem), then
// triangulation of the inliers with cheirality / reprojection checks and the parallax test that
// rejects short baselines and pure rotations.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "trailscope/depth_sfm/intrinsics.h"
#include "trailscope/depth_sfm/sfm_options.h"

namespace trailscope::depth_sfm {

struct TwoViewResult {
  bool ok = false;
  std::string reason;  // why it failed, or "ok"
  // Pose of the current camera in the reference camera's frame (T_ref_cur), translation scaled so
  // the median depth of the triangulated points in the reference camera is 1.
  Eigen::Isometry3d T_ref_cur = Eigen::Isometry3d::Identity();
  int ransac_inliers = 0;
  int ransac_iterations = 0;
  std::vector<int> point_index;             // correspondence index of each triangulated point
  std::vector<Eigen::Vector3d> points_ref;  // the points, in the reference camera frame
  double median_parallax_deg = 0;
};

// px_ref[i] and px_cur[i] are one correspondence. The RANSAC draws from `seed` only.
TwoViewResult InitializeTwoView(const std::vector<Eigen::Vector2d>& px_ref,
                                const std::vector<Eigen::Vector2d>& px_cur, const PinholeCamera& K,
                                const InitOptions& init, const TriangulationOptions& tri,
                                uint64_t seed);

}  // namespace trailscope::depth_sfm
