#include "trailscope/eval/pose_association.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace trailscope::eval {

std::vector<PosePair> AssociateByTimestamp(const records::Trajectory& estimate,
                                           const records::Trajectory& ground_truth,
                                           double max_time_difference_s) {
  if (!(max_time_difference_s >= 0.0 && std::isfinite(max_time_difference_s))) {
    throw std::invalid_argument("AssociateByTimestamp: max_time_difference_s must be >= 0");
  }
  // In integer nanoseconds (a window over 1e9 s, 31 years, is all of any recording), so Unix-epoch
  // stamps compare exactly and ties are real ties.
  const int64_t window_ns =
      static_cast<int64_t>(std::llround(std::min(max_time_difference_s, 1e9) * 1e9));
  // Ground-truth indices sorted by time, to find each estimate's window by binary search.
  std::vector<size_t> gt_order(ground_truth.size());
  std::iota(gt_order.begin(), gt_order.end(), 0);
  std::stable_sort(gt_order.begin(), gt_order.end(),
                   [&](size_t a, size_t b) { return ground_truth[a].t_ns < ground_truth[b].t_ns; });
  std::vector<int64_t> gt_times;
  gt_times.reserve(gt_order.size());
  for (size_t j : gt_order) gt_times.push_back(ground_truth[j].t_ns);

  struct Candidate {
    PosePair pair;
    int64_t dt_ns;
  };
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < estimate.size(); ++i) {
    const int64_t t = estimate[i].t_ns;
    auto it = std::lower_bound(gt_times.begin(), gt_times.end(), t - window_ns);
    for (; it != gt_times.end() && *it <= t + window_ns; ++it) {
      const size_t j = gt_order[static_cast<size_t>(it - gt_times.begin())];
      const int64_t dt = t - ground_truth[j].t_ns;
      candidates.push_back({{i, j, dt * 1e-9}, dt});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::make_tuple(std::llabs(a.dt_ns), a.pair.estimate, a.pair.ground_truth) <
           std::make_tuple(std::llabs(b.dt_ns), b.pair.estimate, b.pair.ground_truth);
  });
  std::vector<bool> est_used(estimate.size(), false), gt_used(ground_truth.size(), false);
  std::vector<PosePair> pairs;
  for (const Candidate& cand : candidates) {
    const PosePair& c = cand.pair;
    if (est_used[c.estimate] || gt_used[c.ground_truth]) continue;
    est_used[c.estimate] = gt_used[c.ground_truth] = true;
    pairs.push_back(c);
  }
  std::sort(pairs.begin(), pairs.end(), [&](const PosePair& a, const PosePair& b) {
    return std::make_tuple(estimate[a.estimate].t_ns, a.estimate) <
           std::make_tuple(estimate[b.estimate].t_ns, b.estimate);
  });
  return pairs;
}

}  // namespace trailscope::eval
