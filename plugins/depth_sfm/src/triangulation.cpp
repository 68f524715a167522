#include "trailscope/depth_sfm/triangulation.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace trailscope::depth_sfm {

const char* ToString(TriangulationStatus s) {
  switch (s) {
    case TriangulationStatus::kOk:
      return "ok";
    case TriangulationStatus::kDegenerate:
      return "degenerate";
    case TriangulationStatus::kBehindCamera:
      return "behind camera";
    case TriangulationStatus::kReprojectionError:
      return "reprojection error";
    case TriangulationStatus::kLowParallax:
      return "low parallax";
  }
  return "unknown";
}

double RayAngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  // atan2 of |a x b| and a.b is accurate for the small angles that matter here.
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / M_PI;
}

TriangulationResult Triangulate(const std::vector<TriangulationView>& views, const PinholeCamera& K,
                                const TriangulationOptions& options) {
  TriangulationResult r;
  if (views.size() < 2) return r;
  // DLT (Hartley & Zisserman 12.2) with bearing b: b x (P X) = 0 gives two independent rows.
  Eigen::MatrixXd A(2 * views.size(), 4);
  std::vector<Eigen::Vector3d> rays_world;
  for (size_t i = 0; i < views.size(); ++i) {
    const Eigen::Vector3d b = K.Bearing(views[i].pixel.x(), views[i].pixel.y());
    Eigen::Matrix<double, 3, 4> P = views[i].T_cam_world.matrix().topRows<3>();
    A.row(2 * i) = b.x() * P.row(2) - b.z() * P.row(0);
    A.row(2 * i + 1) = b.y() * P.row(2) - b.z() * P.row(1);
    rays_world.push_back(views[i].T_cam_world.linear().transpose() * b);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::Vector4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return r;  // point at infinity
  r.X_world = h.head<3>() / h(3);
  if (!r.X_world.allFinite()) return r;
  for (size_t i = 0; i < rays_world.size(); ++i)
    for (size_t j = i + 1; j < rays_world.size(); ++j)
      r.parallax_deg = std::max(r.parallax_deg, RayAngleDeg(rays_world[i], rays_world[j]));
  bool behind = false;
  for (const TriangulationView& v : views) {
    const Eigen::Vector3d Xc = v.T_cam_world * r.X_world;
    if (Xc.z() <= options.min_depth) {
      behind = true;
      continue;
    }
    r.max_reprojection_error_px =
        std::max(r.max_reprojection_error_px, (K.Project(Xc) - v.pixel).norm());
  }
  if (behind)
    r.status = TriangulationStatus::kBehindCamera;
  else if (r.max_reprojection_error_px > options.max_reprojection_error_px)
    r.status = TriangulationStatus::kReprojectionError;
  else if (r.parallax_deg < options.min_parallax_deg)
    r.status = TriangulationStatus::kLowParallax;
  else
    r.status = TriangulationStatus::kOk;
  return r;
}

}  // namespace trailscope::depth_sfm
