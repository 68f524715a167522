// Evaluation helpers for depth sources: Umeyama Sim(3) alignment of trajectories and the absolute
// trajectory error (ATE) after alignment (evaluation protocol in algorithms.md).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "trailscope/depth_lsd/lie.h"

namespace trailscope::depth_lsd {

struct TrajectoryAlignment {
  Sim3 S_gt_est;           // maps estimated positions onto ground truth
  double ate_rmse = 0;     // RMSE of aligned positions (ground-truth units)
  double path_length = 0;  // of the ground truth
  double ate_fraction() const { return path_length > 0 ? ate_rmse / path_length : 0.0; }
  bool valid = false;
};

// Umeyama (1991) least-squares similarity dst ≈ s·R·src + t. Needs ≥ 3 non-collinear points.
bool UmeyamaSim3(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, Sim3* S_dst_src);

// Aligns estimated camera centres to ground-truth ones (same length, paired) and reports the ATE.
TrajectoryAlignment AlignTrajectory(const std::vector<Vec3>& estimated,
                                    const std::vector<Vec3>& ground_truth);

}  // namespace trailscope::depth_lsd
