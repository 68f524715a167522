#include "trailscope/eval/pose_association.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace trailscope::eval {

std::vector<PosePair> AssociateByTimestamp(const Trajectory& estimate,
                                           const Trajectory& ground_truth,
                                           double max_time_difference_s) {
  if (!(max_time_difference_s >= 0.0 && std::isfinite(max_time_difference_s))) {
    throw std::invalid_argument("AssociateByTimestamp: max_time_difference_s must be >= 0");
  }
  // Ground-truth indices sorted by time, to find each estimate's window by binary search.
  std::vector<size_t> gt_order(ground_truth.size());
  std::iota(gt_order.begin(), gt_order.end(), 0);
  std::stable_sort(gt_order.begin(), gt_order.end(),
                   [&](size_t a, size_t b) { return ground_truth[a].t < ground_truth[b].t; });
  std::vector<double> gt_times;
  gt_times.reserve(gt_order.size());
  for (size_t j : gt_order) gt_times.push_back(ground_truth[j].t);

  std::vector<PosePair> candidates;
  for (size_t i = 0; i < estimate.size(); ++i) {
    const double t = estimate[i].t;
    auto it = std::lower_bound(gt_times.begin(), gt_times.end(), t - max_time_difference_s);
    for (; it != gt_times.end() && *it <= t + max_time_difference_s; ++it) {
      const size_t j = gt_order[static_cast<size_t>(it - gt_times.begin())];
      candidates.push_back({i, j, t - ground_truth[j].t});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const PosePair& a, const PosePair& b) {
    return std::make_tuple(std::fabs(a.dt), a.estimate, a.ground_truth) <
           std::make_tuple(std::fabs(b.dt), b.estimate, b.ground_truth);
  });
  std::vector<bool> est_used(estimate.size(), false), gt_used(ground_truth.size(), false);
  std::vector<PosePair> pairs;
  for (const PosePair& c : candidates) {
    if (est_used[c.estimate] || gt_used[c.ground_truth]) continue;
    est_used[c.estimate] = gt_used[c.ground_truth] = true;
    pairs.push_back(c);
  }
  std::sort(pairs.begin(), pairs.end(), [&](const PosePair& a, const PosePair& b) {
    return std::make_tuple(estimate[a.estimate].t, a.estimate) <
           std::make_tuple(estimate[b.estimate].t, b.estimate);
  });
  return pairs;
}

}  // namespace trailscope::eval
