#include "trailscope/eval/relative_pose_error.h"

#include <cmath>
#include <stdexcept>

namespace trailscope::eval {
namespace {

Eigen::Isometry3d ToIsometry(const records::StampedPose& p, double scale) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.orientation.toRotationMatrix();
  T.translation() = scale * p.position;
  return T;
}

// Rotation angle of a rotation matrix, robust near 0 and π (via the quaternion).
double RotationAngle(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return 2.0 * std::atan2(q.vec().norm(), std::fabs(q.w()));
}

}  // namespace

bool RpeOptions::IsValid(std::string* error) const {
  if (!(max_time_difference_s >= 0.0 && std::isfinite(max_time_difference_s))) {
    if (error) *error = "max_time_difference_s must be finite and >= 0";
    return false;
  }
  if (delta < 1) {
    if (error) *error = "delta must be >= 1";
    return false;
  }
  return true;
}

RpeResult ComputeRpe(const records::Trajectory& estimate, const records::Trajectory& ground_truth,
                     const RpeOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("RpeOptions: " + error);
  RpeResult out;
  const std::vector<PosePair> pairs =
      AssociateByTimestamp(estimate, ground_truth, options.max_time_difference_s);
  if (pairs.size() <= static_cast<size_t>(options.delta)) {
    out.reason = std::to_string(pairs.size()) + " associated poses: too few for delta " +
                 std::to_string(options.delta);
    return out;
  }
  if (options.scale_from_sim3) {
    std::vector<Eigen::Vector3d> est, gt;
    for (const PosePair& p : pairs) {
      est.push_back(estimate[p.estimate].position);
      gt.push_back(ground_truth[p.ground_truth].position);
    }
    const SimilarityTransform sim3 = AlignUmeyama(est, gt, {});
    if (!sim3.valid) {
      out.reason = "scale alignment failed: " + sim3.reason;
      return out;
    }
    out.scale = sim3.scale;
  }
  for (size_t k = 0; k + options.delta < pairs.size(); ++k) {
    const PosePair& a = pairs[k];
    const PosePair& b = pairs[k + options.delta];
    const Eigen::Isometry3d Q = ToIsometry(ground_truth[a.ground_truth], 1.0).inverse() *
                                ToIsometry(ground_truth[b.ground_truth], 1.0);
    const Eigen::Isometry3d P = ToIsometry(estimate[a.estimate], out.scale).inverse() *
                                ToIsometry(estimate[b.estimate], out.scale);
    const Eigen::Isometry3d E = Q.inverse() * P;
    out.translation_errors.push_back(E.translation().norm());
    out.rotation_errors_rad.push_back(RotationAngle(E.linear()));
  }
  out.relative_pairs = static_cast<int>(out.translation_errors.size());
  out.translation = SummarizeErrors(out.translation_errors);
  out.rotation_rad = SummarizeErrors(out.rotation_errors_rad);
  out.valid = true;
  return out;
}

}  // namespace trailscope::eval
