// Absolute trajectory error (ATE) of an estimated trajectory against ground truth, after
// associating poses by timestamp and aligning the estimated camera centres onto the ground-truth
// ones with Umeyama (Sim(3) by default: monocular maps have no metric scale; SE(3) as an option).
//
// Errors are the Euclidean distances ‖s·R·p_est + t − p_gt‖ in ground-truth units.
// The ground-truth path length is the length of the polyline through the ASSOCIATED ground-truth
// positions in time order (the part of the flight the estimate covers); rmse_fraction_of_path =
// rmse / path length (NaN when the path length is 0).
#pragma once

#include <string>
#include <vector>

#include "trailscope/eval/pose_association.h"
#include "trailscope/eval/statistics.h"
#include "trailscope/eval/umeyama_alignment.h"
#include "trailscope/records/tum_trajectory.h"

namespace trailscope::eval {

struct AteOptions {
  // Maximum |t_est − t_gt| for two poses to be associated (s); the TUM benchmark tools use 0.02.
  double max_time_difference_s = 0.02;
  // Alignment: with_scale = true is Sim(3), false is SE(3).
  UmeyamaOptions alignment;

  bool IsValid(std::string* error) const;
};

struct AteResult {
  bool valid = false;
  std::string reason;             // why the ATE could not be computed (empty when valid)
  std::vector<PosePair> pairs;    // the associations used
  SimilarityTransform alignment;  // maps estimated positions onto ground truth
  ErrorStats error;               // over `errors`
  std::vector<double> errors;     // per pair, in `pairs` order
  double gt_path_length = 0.0;    // over the associated ground-truth positions
  double rmse_fraction_of_path = 0.0;
  std::vector<Eigen::Vector3d> aligned_estimate;  // s·R·p_est + t, in `pairs` order (for plots)
  std::vector<Eigen::Vector3d> ground_truth;      // matching ground-truth positions
};

AteResult ComputeAte(const records::Trajectory& estimate, const records::Trajectory& ground_truth,
                     const AteOptions& options = {});

// The same for positions already paired (estimate[i] with ground_truth[i]): the alignment, the
// errors and the path length as ComputeAte computes them after association; `pairs` stays empty.
// The cores' tests score their trajectories with it. Throws std::invalid_argument for different
// lengths or invalid options.
AteResult AteOfPositions(const std::vector<Eigen::Vector3d>& estimate,
                         const std::vector<Eigen::Vector3d>& ground_truth,
                         const UmeyamaOptions& alignment = {});

}  // namespace trailscope::eval
