// Association of estimated and ground-truth poses by timestamp.
//
// Every (estimated, ground-truth) pair with |t_est − t_gt| ≤ max_time_difference_s is a candidate;
// candidates are taken greedily from the smallest time difference (ties: lower estimate index, then
// lower ground-truth index), each pose used at most once — the rule of the TUM RGB-D benchmark's
// associate.py, here without its time offset. The result is in increasing estimated-time order.
#pragma once

#include <vector>

#include "trailscope/records/tum_trajectory.h"

namespace trailscope::eval {

struct PosePair {
  size_t estimate = 0;      // index into the estimated trajectory
  size_t ground_truth = 0;  // index into the ground-truth trajectory
  double dt = 0.0;          // t_est − t_gt (s)
};

// Throws std::invalid_argument when max_time_difference_s is negative or not finite.
std::vector<PosePair> AssociateByTimestamp(const records::Trajectory& estimate,
                                           const records::Trajectory& ground_truth,
                                           double max_time_difference_s);

}  // namespace trailscope::eval
