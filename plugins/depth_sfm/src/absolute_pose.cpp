#include "trailscope/depth_sfm/absolute_pose.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>
#include <opengv/absolute_pose/CentralAbsoluteAdapter.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac_problems/absolute_pose/AbsolutePoseSacProblem.hpp>
#include <sstream>
#include <stdexcept>

#include "opengv_seeding.h"

namespace trailscope::depth_sfm {

namespace {
using Problem = opengv::sac_problems::absolute_pose::AbsolutePoseSacProblem;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Huber cost of a residual norm r and its IRLS weight.
double HuberCost(double r, double delta) {
  return r <= delta ? 0.5 * r * r : delta * (r - 0.5 * delta);
}
double HuberWeight(double r, double delta) { return r <= delta ? 1.0 : delta / r; }

double RobustCost(const std::vector<Eigen::Vector2d>& px, const std::vector<Eigen::Vector3d>& X,
                  const std::vector<unsigned char>& use, const PinholeCamera& K,
                  const Eigen::Isometry3d& T_cw, double delta) {
  double c = 0;
  for (size_t i = 0; i < px.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const Eigen::Vector3d Xc = T_cw * X[i];
    // A point behind the camera costs as much as a far outlier (it cannot be an inlier).
    const double r = Xc.z() > 1e-9 ? (K.Project(Xc) - px[i]).norm() : 1e3;
    c += HuberCost(r, delta);
  }
  return c;
}
}  // namespace

RefinementResult RefinePose(const std::vector<Eigen::Vector2d>& pixels,
                            const std::vector<Eigen::Vector3d>& points_world,
                            const std::vector<unsigned char>& use, const PinholeCamera& K,
                            const Eigen::Isometry3d& T_world_cam, int max_iterations,
                            double huber_delta_px) {
  RefinementResult out;
  Eigen::Isometry3d T_cw = T_world_cam.inverse();
  double cost = RobustCost(pixels, points_world, use, K, T_cw, huber_delta_px);
  out.initial_cost = cost;
  for (int it = 0; it < max_iterations; ++it) {
    // Left perturbation T_cw <- exp(delta) T_cw, delta = (omega, v): dXc/d(delta) = [-[Xc]x, I].
    Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t i = 0; i < pixels.size(); ++i) {
      if (!use.empty() && !use[i]) continue;
      const Eigen::Vector3d Xc = T_cw * points_world[i];
      if (Xc.z() <= 1e-9) continue;
      const Eigen::Vector2d r = K.Project(Xc) - pixels[i];
      const double w = HuberWeight(r.norm(), huber_delta_px);
      const double iz = 1.0 / Xc.z();
      Eigen::Matrix<double, 2, 3> Jp;
      Jp << K.fx * iz, 0, -K.fx * Xc.x() * iz * iz, 0, K.fy * iz, -K.fy * Xc.y() * iz * iz;
      Eigen::Matrix<double, 3, 6> Jx;
      Jx << -Skew(Xc), Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 2, 6> J = Jp * Jx;
      H.noalias() += w * J.transpose() * J;
      g.noalias() += w * J.transpose() * r;
    }
    const Eigen::Matrix<double, 6, 1> delta = H.ldlt().solve(-g);
    if (!delta.allFinite()) break;
    Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
    const double angle = delta.head<3>().norm();
    if (angle > 0)
      step.linear() = Eigen::AngleAxisd(angle, delta.head<3>() / angle).toRotationMatrix();
    step.translation() = delta.tail<3>();
    const Eigen::Isometry3d candidate = step * T_cw;
    const double new_cost = RobustCost(pixels, points_world, use, K, candidate, huber_delta_px);
    ++out.iterations;
    if (new_cost > cost) break;  // Gauss-Newton overshoot: keep the last good pose
    T_cw = candidate;
    const bool converged = cost - new_cost < 1e-9 * (1.0 + cost) || delta.norm() < 1e-10;
    cost = new_cost;
    if (converged) break;
  }
  // Re-orthonormalise the rotation after repeated products.
  Eigen::Quaterniond q(T_cw.linear());
  T_cw.linear() = q.normalized().toRotationMatrix();
  out.T_world_cam = T_cw.inverse();
  out.final_cost = cost;
  return out;
}

AbsolutePoseResult EstimateAbsolutePose(const std::vector<Eigen::Vector2d>& pixels,
                                        const std::vector<Eigen::Vector3d>& points_world,
                                        const PinholeCamera& K, const TrackingOptions& options,
                                        uint64_t seed) {
  if (pixels.size() != points_world.size())
    throw std::invalid_argument("estimate_absolute_pose: pixels and points differ in size");
  AbsolutePoseResult out;
  std::ostringstream why;
  const int n = static_cast<int>(pixels.size());
  out.inlier.assign(n, 0);
  if (n < options.min_inliers) {
    why << "too few tracked map points: " << n << " < " << options.min_inliers;
    out.reason = why.str();
    return out;
  }
  opengv::bearingVectors_t bearings;
  opengv::points_t points;
  bearings.reserve(n);
  points.reserve(n);
  for (int i = 0; i < n; ++i) {
    bearings.push_back(K.Bearing(pixels[i].x(), pixels[i].y()));
    points.push_back(points_world[i]);
  }
  opengv::absolute_pose::CentralAbsoluteAdapter adapter(bearings, points);
  auto problem = std::make_shared<Problem>(
      adapter, options.algorithm == AbsolutePoseAlgorithm::kKneip ? Problem::KNEIP : Problem::EPNP,
      /*randomSeed=*/false);
  internal::SeedOpengvProblem(*problem, seed);
  opengv::sac::Ransac<Problem> ransac;
  ransac.sac_model_ = problem;
  ransac.threshold_ = AngularThreshold(K, options.ransac_threshold_px);
  ransac.max_iterations_ = options.ransac_max_iterations;
  ransac.probability_ = options.ransac_probability;
  if (!ransac.computeModel(0)) {
    out.reason = "absolute-pose RANSAC found no model";
    return out;
  }
  out.ransac_iterations = ransac.iterations_;
  out.ransac_inliers = static_cast<int>(ransac.inliers_.size());
  // OpenGV returns [R | t] with R camera-to-world and t the camera centre: T_world_cam.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = ransac.model_coefficients_.leftCols<3>();
  T.translation() = ransac.model_coefficients_.col(3);
  std::vector<unsigned char> use(n, 0);
  for (int i : ransac.inliers_) use[i] = 1;
  const RefinementResult ref = RefinePose(pixels, points_world, use, K, T,
                                          options.refine_iterations, options.huber_delta_px);
  out.T_world_cam = ref.T_world_cam;
  const Eigen::Isometry3d T_cw = ref.T_world_cam.inverse();
  double sq = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d Xc = T_cw * points_world[i];
    if (Xc.z() <= 1e-9) continue;
    const double e = (K.Project(Xc) - pixels[i]).norm();
    if (e < options.inlier_threshold_px) {
      out.inlier[i] = 1;
      ++out.num_inliers;
      sq += e * e;
    }
  }
  out.rmse_px = out.num_inliers ? std::sqrt(sq / out.num_inliers) : 0;
  const double ratio = static_cast<double>(out.num_inliers) / n;
  if (out.num_inliers < options.min_inliers) {
    why << "too few pose inliers: " << out.num_inliers << " < " << options.min_inliers;
    out.reason = why.str();
    return out;
  }
  if (ratio < options.min_inlier_ratio) {
    why << "pose inlier ratio " << ratio << " < " << options.min_inlier_ratio;
    out.reason = why.str();
    return out;
  }
  out.ok = true;
  out.reason = "ok";
  return out;
}

}  // namespace trailscope::depth_sfm
