// Tracking a frame against the map: absolute pose from OpenGV's Kneip P3P or EPnP inside OpenGV's
// RANSAC (AbsolutePoseSacProblem), then a motion-only Gauss-Newton refinement of the reprojection
// error with a Huber weight (analytic Jacobian on SE(3)).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "trailscope/depth_sfm/intrinsics.h"
#include "trailscope/depth_sfm/sfm_options.h"

namespace trailscope::depth_sfm {

struct AbsolutePoseResult {
  bool ok = false;
  std::string reason;
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  std::vector<unsigned char> inlier;  // per correspondence, after refinement
  int num_inliers = 0;
  int ransac_inliers = 0;
  int ransac_iterations = 0;
  double rmse_px = 0;  // reprojection RMSE over the inliers after refinement
};

// pixels[i] observes points_world[i]. Fails (ok = false, with a reason) when RANSAC finds no model
// or the refined inliers are below TrackingOptions::min_inliers / min_inlier_ratio.
AbsolutePoseResult EstimateAbsolutePose(const std::vector<Eigen::Vector2d>& pixels,
                                        const std::vector<Eigen::Vector3d>& points_world,
                                        const PinholeCamera& K, const TrackingOptions& options,
                                        uint64_t seed);

struct RefinementResult {
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;  // robust cost (sum of Huber of pixel errors)
};

// Motion-only Gauss-Newton: minimises sum_i huber(|pi(T_cam_world X_i) - u_i|) over the pose,
// starting from `T_world_cam`, using correspondences with use[i] != 0 (all when empty).
RefinementResult RefinePose(const std::vector<Eigen::Vector2d>& pixels,
                            const std::vector<Eigen::Vector3d>& points_world,
                            const std::vector<unsigned char>& use, const PinholeCamera& K,
                            const Eigen::Isometry3d& T_world_cam, int max_iterations,
                            double huber_delta_px);

}  // namespace trailscope::depth_sfm
