#include "trailscope/eval/umeyama_alignment.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <stdexcept>

namespace trailscope::eval {

bool UmeyamaOptions::IsValid(std::string* error) const {
  if (min_points < 3) {
    if (error) *error = "min_points must be >= 3";
    return false;
  }
  if (!(degeneracy_ratio >= 0.0 && degeneracy_ratio < 1.0)) {
    if (error) *error = "degeneracy_ratio must be in [0, 1)";
    return false;
  }
  return true;
}

SimilarityTransform AlignUmeyama(const std::vector<Eigen::Vector3d>& source,
                                 const std::vector<Eigen::Vector3d>& target,
                                 const UmeyamaOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("UmeyamaOptions: " + error);
  if (source.size() != target.size()) {
    throw std::invalid_argument("AlignUmeyama: source and target must have the same length");
  }
  SimilarityTransform out;
  const size_t n = source.size();
  if (n < static_cast<size_t>(options.min_points)) {
    out.reason = "too few point pairs (" + std::to_string(n) + " < " +
                 std::to_string(options.min_points) + ")";
    return out;
  }
  Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_y = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    mean_x += source[i];
    mean_y += target[i];
  }
  mean_x /= static_cast<double>(n);
  mean_y /= static_cast<double>(n);
  double var_x = 0.0;                             // σ_x², eq. 36
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();  // Σ_xy, eq. 38
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d dx = source[i] - mean_x;
    var_x += dx.squaredNorm();
    cov += (target[i] - mean_y) * dx.transpose();
  }
  var_x /= static_cast<double>(n);
  cov /= static_cast<double>(n);
  if (!(var_x > 0.0)) {
    out.reason = "source points are all identical";
    return out;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Vector3d d = svd.singularValues();
  if (!(d(1) > options.degeneracy_ratio * d(0))) {
    out.reason = "points are collinear: rotation is not determined";
    return out;
  }
  // eq. 43: S = diag(1, 1, −1) when det(U)·det(V) < 0 (a reflection would fit better).
  Eigen::Vector3d s_diag(1.0, 1.0, 1.0);
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s_diag(2) = -1.0;
  out.rotation = svd.matrixU() * s_diag.asDiagonal() * svd.matrixV().transpose();  // eq. 40
  out.scale = options.with_scale ? d.dot(s_diag) / var_x : 1.0;                    // eq. 42
  out.translation = mean_y - out.scale * out.rotation * mean_x;                    // eq. 41
  out.valid = true;
  return out;
}

}  // namespace trailscope::eval
