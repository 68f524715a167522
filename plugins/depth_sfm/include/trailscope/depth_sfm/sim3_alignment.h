// Evaluation helpers: Sim(3) alignment of an estimated trajectory to ground truth (Umeyama 1991,
// "Least-squares estimation of transformation parameters between two point patterns", via
// Eigen::umeyama) and the absolute trajectory error after it (Sturm et al. 2012, TUM RGB-D).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace trailscope::depth_sfm {

struct Sim3Alignment {
  bool ok = false;
  double scale = 1.0;  // gt ~ scale * R * est + t
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double ate_rmse = 0;     // RMSE of positions after alignment (ground-truth units)
  double path_length = 0;  // length of the ground-truth path
  Eigen::Vector3d apply(const Eigen::Vector3d& p) const { return scale * (R * p) + t; }
};

// Aligns estimated positions to ground-truth positions (same order, >= 3, not all collinear).
Sim3Alignment AlignSim3(const std::vector<Eigen::Vector3d>& estimated,
                        const std::vector<Eigen::Vector3d>& ground_truth);

}  // namespace trailscope::depth_sfm
