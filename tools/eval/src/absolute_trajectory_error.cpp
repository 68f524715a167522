#include "trailscope/eval/absolute_trajectory_error.h"

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {

bool AteOptions::IsValid(std::string* error) const {
  if (!(max_time_difference_s >= 0.0 && std::isfinite(max_time_difference_s))) {
    if (error) *error = "max_time_difference_s must be finite and >= 0";
    return false;
  }
  return alignment.IsValid(error);
}

AteResult ComputeAte(const records::Trajectory& estimate, const records::Trajectory& ground_truth,
                     const AteOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("AteOptions: " + error);
  std::vector<PosePair> pairs =
      AssociateByTimestamp(estimate, ground_truth, options.max_time_difference_s);
  std::vector<Eigen::Vector3d> est, gt;
  for (const PosePair& p : pairs) {
    est.push_back(estimate[p.estimate].position);
    gt.push_back(ground_truth[p.ground_truth].position);
  }
  AteResult out = AteOfPositions(est, gt, options.alignment);
  out.pairs = std::move(pairs);
  if (!out.valid) out.reason += " (" + std::to_string(out.pairs.size()) + " associated poses)";
  return out;
}

AteResult AteOfPositions(const std::vector<Eigen::Vector3d>& est,
                         const std::vector<Eigen::Vector3d>& gt, const UmeyamaOptions& alignment) {
  AteResult out;
  out.alignment = AlignUmeyama(est, gt, alignment);
  if (!out.alignment.valid) {
    out.reason = "alignment failed: " + out.alignment.reason;
    return out;
  }
  for (size_t k = 0; k < est.size(); ++k) {
    out.aligned_estimate.push_back(out.alignment.Apply(est[k]));
    out.errors.push_back((out.aligned_estimate.back() - gt[k]).norm());
    if (k > 0) out.gt_path_length += (gt[k] - gt[k - 1]).norm();
  }
  out.ground_truth = gt;
  out.error = SummarizeErrors(out.errors);
  out.rmse_fraction_of_path = RatioOrNaN(out.error.rmse, out.gt_path_length);
  out.valid = true;
  return out;
}

}  // namespace trailscope::eval
