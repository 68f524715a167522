#include "trailscope/depth_lsd/evaluation.h"

#include <Eigen/SVD>
#include <cmath>

namespace trailscope::depth_lsd {

bool UmeyamaSim3(const std::vector<Vec3>& src, const std::vector<Vec3>& dst, Sim3* S) {
  const size_t n = src.size();
  if (n < 3 || dst.size() != n) return false;
  Vec3 ms = Vec3::Zero(), md = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) ms += src[i], md += dst[i];
  ms /= static_cast<double>(n), md /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  double var_s = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3 a = src[i] - ms, b = dst[i] - md;
    cov += b * a.transpose();
    var_s += a.squaredNorm();
  }
  cov /= static_cast<double>(n);
  var_s /= static_cast<double>(n);
  if (var_s < 1e-18) return false;
  Eigen::JacobiSVD<Mat3> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 D = Mat3::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) D(2, 2) = -1;  // no reflection
  const Mat3 R = svd.matrixU() * D * svd.matrixV().transpose();
  const double s = (svd.singularValues().asDiagonal() * D).trace() / var_s;
  const Vec3 t = md - s * R * ms;
  *S = Sim3(Eigen::Quaterniond(R), t, s);
  return true;
}

TrajectoryAlignment AlignTrajectory(const std::vector<Vec3>& est, const std::vector<Vec3>& gt) {
  TrajectoryAlignment out;
  if (!UmeyamaSim3(est, gt, &out.S_gt_est)) return out;
  double se = 0;
  for (size_t i = 0; i < est.size(); ++i) se += (out.S_gt_est * est[i] - gt[i]).squaredNorm();
  out.ate_rmse = std::sqrt(se / static_cast<double>(est.size()));
  for (size_t i = 1; i < gt.size(); ++i) out.path_length += (gt[i] - gt[i - 1]).norm();
  out.valid = true;
  return out;
}

}  // namespace trailscope::depth_lsd
