// Relative pose error (RPE, Sturm et al. IROS 2012): drift over a fixed frame delta.
//
// Poses are associated by timestamp; for associated index k and k + delta (delta counts
// associated poses, i.e. frames that have a pose in both trajectories),
//   Q = Q_k⁻¹·Q_{k+Δ} (ground truth), P = P_k⁻¹·P_{k+Δ} (estimate), E = Q⁻¹·P,
// translation error ‖trans(E)‖ and rotation error angle(rot(E)) ∈ [0, π].
// A monocular estimate has an arbitrary scale: with scale_from_sim3 (default) its relative
// translations are multiplied by the Sim(3) scale of the Umeyama alignment of the positions;
// metric sources set it false.
#pragma once

#include <string>
#include <vector>

#include "trailscope/eval/pose_association.h"
#include "trailscope/eval/statistics.h"
#include "trailscope/eval/umeyama_alignment.h"
#include "trailscope/records/tum_trajectory.h"

namespace trailscope::eval {

struct RpeOptions {
  // Maximum |t_est − t_gt| for association (s); TUM benchmark default 0.02.
  double max_time_difference_s = 0.02;
  // Frame delta, in associated poses (1 = consecutive frames).
  int delta = 1;
  // Scale estimated relative translations by the Sim(3) alignment scale (monocular maps).
  bool scale_from_sim3 = true;

  bool IsValid(std::string* error) const;
};

struct RpeResult {
  bool valid = false;
  std::string reason;
  int relative_pairs = 0;  // number of (k, k + delta) pairs
  double scale = 1.0;      // applied to estimated translations
  ErrorStats translation;  // ground-truth units
  ErrorStats rotation_rad;
  std::vector<double> translation_errors;
  std::vector<double> rotation_errors_rad;
};

RpeResult ComputeRpe(const records::Trajectory& estimate, const records::Trajectory& ground_truth,
                     const RpeOptions& options = {});

}  // namespace trailscope::eval
