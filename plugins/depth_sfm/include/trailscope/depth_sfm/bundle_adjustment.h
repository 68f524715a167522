// Local bundle adjustment in Ceres: camera poses (unit quaternion on Ceres' EigenQuaternionManifold
// + translation) and 3-D points, pixel reprojection residuals with automatic derivatives and a
// Huber loss. Afterwards, a covariance per point for the inverse-depth variance of the keyframes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "trailscope/depth_sfm/intrinsics.h"
#include "trailscope/depth_sfm/sfm_options.h"

namespace trailscope::depth_sfm {

struct BaCamera {
  Eigen::Quaterniond q_cam_world = Eigen::Quaterniond::Identity();  // rotation world -> camera
  Eigen::Vector3d t_cam_world = Eigen::Vector3d::Zero();            // X_cam = R X_world + t
  bool fixed = false;
};
struct BaPoint {
  Eigen::Vector3d X_world = Eigen::Vector3d::Zero();
};
struct BaObservation {
  int camera = 0;
  int point = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
};
struct BaProblem {
  std::vector<BaCamera> cameras;
  std::vector<BaPoint> points;
  std::vector<BaObservation> observations;
};

struct BundleSummary {
  bool ok = false;
  std::string reason;  // Ceres' termination message, or why nothing ran
  int iterations = 0;
  double initial_rmse_px = 0;  // over all observations, before / after
  double final_rmse_px = 0;
  double solve_ms = 0;
  std::vector<double> residual_px;  // per observation, after
  // Per point: 3x3 covariance of X_world, sigma^2 (J_p^T W J_p)^-1 with the cameras held at their
  // optimum. This is the point block of the inverse of the point-only Hessian (the conditional
  // covariance given the cameras): it ignores the camera uncertainty and therefore under-estimates
  // the marginal covariance, most for points seen by few, close keyframes. W are the Huber weights
  // at the solution, sigma = BundleOptions::pixel_noise_px.
  std::vector<Eigen::Matrix3d> point_covariance;
  std::vector<unsigned char> covariance_valid;
};

// Optimises problem->cameras (except fixed ones) and problem->points in place. Throws
// std::invalid_argument on indices out of range.
BundleSummary BundleAdjust(BaProblem* problem, const PinholeCamera& K,
                           const BundleOptions& options);

// Variance of the inverse depth 1/z of X_world in a camera, from the point covariance:
// d(1/z)/dX = -(1/z^2) r3 with r3 the third row of R_cam_world (first-order propagation).
double InverseDepthVariance(const Eigen::Matrix3d& cov_world, const Eigen::Quaterniond& q_cam_world,
                            const Eigen::Vector3d& t_cam_world, const Eigen::Vector3d& X_world);

}  // namespace trailscope::depth_sfm
