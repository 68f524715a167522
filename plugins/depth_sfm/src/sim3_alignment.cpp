#include "trailscope/depth_sfm/sim3_alignment.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace trailscope::depth_sfm {

Sim3Alignment AlignSim3(const std::vector<Eigen::Vector3d>& estimated,
                        const std::vector<Eigen::Vector3d>& ground_truth) {
  if (estimated.size() != ground_truth.size())
    throw std::invalid_argument("align_sim3: trajectories differ in length");
  Sim3Alignment a;
  const int n = static_cast<int>(estimated.size());
  for (int i = 1; i < n; ++i) a.path_length += (ground_truth[i] - ground_truth[i - 1]).norm();
  if (n < 3) return a;
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    src.col(i) = estimated[i];
    dst.col(i) = ground_truth[i];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, /*with_scaling=*/true);
  if (!T.allFinite()) return a;
  const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  a.scale = std::cbrt(sR.determinant());
  if (!(a.scale > 0)) return a;
  a.R = sR / a.scale;
  a.t = T.topRightCorner<3, 1>();
  double sq = 0;
  for (int i = 0; i < n; ++i) sq += (a.apply(estimated[i]) - ground_truth[i]).squaredNorm();
  a.ate_rmse = std::sqrt(sq / n);
  a.ok = true;
  return a;
}

}  // namespace trailscope::depth_sfm
