#include "trailscope/depth_sfm/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace trailscope::depth_sfm {

namespace {

// Pixel reprojection residual of one observation; parameters: quaternion (x, y, z, w, Eigen's
// storage order, as EigenQuaternionManifold expects), translation, point.
struct ReprojectionCost {
  ReprojectionCost(const Eigen::Vector2d& pixel, const PinholeCamera& K) : u(pixel), K(K) {}
  template <typename T>
  bool operator()(const T* q, const T* t, const T* X, T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> rotation(q);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> translation(t);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> point(X);
    const Eigen::Matrix<T, 3, 1> Xc = rotation * point + translation;
    // Cheirality is checked by the caller's culling; guard the division only.
    const T z = Xc.z() > T(1e-9) ? Xc.z() : T(1e-9);
    residual[0] = T(K.fx) * Xc.x() / z + T(K.cx) - T(u.x());
    residual[1] = T(K.fy) * Xc.y() / z + T(K.cy) - T(u.y());
    return true;
  }
  Eigen::Vector2d u;
  PinholeCamera K;
};

double ReprojectionError(const PinholeCamera& K, const Eigen::Quaterniond& q,
                         const Eigen::Vector3d& t, const Eigen::Vector3d& X,
                         const Eigen::Vector2d& u) {
  const Eigen::Vector3d Xc = q * X + t;
  if (Xc.z() <= 1e-9) return 1e3;
  return (K.Project(Xc) - u).norm();
}

}  // namespace

double InverseDepthVariance(const Eigen::Matrix3d& cov_world, const Eigen::Quaterniond& q_cam_world,
                            const Eigen::Vector3d& t_cam_world, const Eigen::Vector3d& X_world) {
  const Eigen::Vector3d Xc = q_cam_world * X_world + t_cam_world;
  const Eigen::Vector3d r3 = q_cam_world.toRotationMatrix().row(2).transpose();
  const Eigen::Vector3d g = -r3 / (Xc.z() * Xc.z());
  return g.dot(cov_world * g);
}

BundleSummary BundleAdjust(BaProblem* problem, const PinholeCamera& K,
                           const BundleOptions& options) {
  BundleSummary out;
  const int nc = static_cast<int>(problem->cameras.size());
  const int np = static_cast<int>(problem->points.size());
  for (const BaObservation& o : problem->observations)
    if (o.camera < 0 || o.camera >= nc || o.point < 0 || o.point >= np)
      throw std::invalid_argument("bundle_adjust: observation index out of range");
  const auto t0 = std::chrono::steady_clock::now();

  // Parameter blocks, Eigen quaternion order (x, y, z, w).
  std::vector<std::array<double, 4>> q(nc);
  std::vector<std::array<double, 3>> t(nc), X(np);
  for (int c = 0; c < nc; ++c) {
    const Eigen::Quaterniond qn = problem->cameras[c].q_cam_world.normalized();
    q[c] = {qn.x(), qn.y(), qn.z(), qn.w()};
    for (int k = 0; k < 3; ++k) t[c][k] = problem->cameras[c].t_cam_world[k];
  }
  for (int p = 0; p < np; ++p)
    for (int k = 0; k < 3; ++k) X[p][k] = problem->points[p].X_world[k];

  double sq0 = 0;
  for (const BaObservation& o : problem->observations) {
    const double e = ReprojectionError(K, problem->cameras[o.camera].q_cam_world.normalized(),
                                       problem->cameras[o.camera].t_cam_world,
                                       problem->points[o.point].X_world, o.pixel);
    sq0 += e * e;
  }
  const size_t nobs = problem->observations.size();
  out.initial_rmse_px = nobs ? std::sqrt(sq0 / nobs) : 0;

  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem ceres_problem(problem_options);
  // One loss object per residual keeps ownership simple (Ceres deletes each once).
  for (const BaObservation& o : problem->observations) {
    auto* cost = new ceres::AutoDiffCostFunction<ReprojectionCost, 2, 4, 3, 3>(
        new ReprojectionCost(o.pixel, K));
    ceres_problem.AddResidualBlock(cost, new ceres::HuberLoss(options.huber_delta_px),
                                   q[o.camera].data(), t[o.camera].data(), X[o.point].data());
  }
  bool any_free = false;
  for (int c = 0; c < nc; ++c) {
    if (!ceres_problem.HasParameterBlock(q[c].data())) continue;
    ceres_problem.SetManifold(q[c].data(), new ceres::EigenQuaternionManifold());
    if (problem->cameras[c].fixed) {
      ceres_problem.SetParameterBlockConstant(q[c].data());
      ceres_problem.SetParameterBlockConstant(t[c].data());
    } else {
      any_free = true;
    }
  }
  if (nobs == 0) {
    out.reason = "no observations";
    return out;
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.num_threads = 1;  // deterministic; the caller owns parallelism
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &ceres_problem, &summary);
  out.iterations = static_cast<int>(summary.iterations.size());
  out.reason = summary.message;
  out.ok = summary.IsSolutionUsable();
  (void)any_free;

  if (out.ok) {
    for (int c = 0; c < nc; ++c) {
      problem->cameras[c].q_cam_world =
          Eigen::Quaterniond(q[c][3], q[c][0], q[c][1], q[c][2]).normalized();
      problem->cameras[c].t_cam_world = Eigen::Vector3d(t[c][0], t[c][1], t[c][2]);
    }
    for (int p = 0; p < np; ++p)
      problem->points[p].X_world = Eigen::Vector3d(X[p][0], X[p][1], X[p][2]);
  }

  // Residuals and the per-point information J_p^T W J_p (analytic Jacobian of the projection with
  // respect to the world point: dpi/dXc * R).
  std::vector<Eigen::Matrix3d> info(np, Eigen::Matrix3d::Zero());
  out.residual_px.resize(nobs);
  double sq1 = 0;
  for (size_t i = 0; i < nobs; ++i) {
    const BaObservation& o = problem->observations[i];
    const BaCamera& cam = problem->cameras[o.camera];
    const Eigen::Vector3d& Xw = problem->points[o.point].X_world;
    const double e = ReprojectionError(K, cam.q_cam_world, cam.t_cam_world, Xw, o.pixel);
    out.residual_px[i] = e;
    sq1 += e * e;
    const Eigen::Vector3d Xc = cam.q_cam_world * Xw + cam.t_cam_world;
    if (Xc.z() <= 1e-9) continue;
    const double iz = 1.0 / Xc.z();
    Eigen::Matrix<double, 2, 3> Jp;
    Jp << K.fx * iz, 0, -K.fx * Xc.x() * iz * iz, 0, K.fy * iz, -K.fy * Xc.y() * iz * iz;
    const Eigen::Matrix<double, 2, 3> J = Jp * cam.q_cam_world.toRotationMatrix();
    const double w = e <= options.huber_delta_px ? 1.0 : options.huber_delta_px / e;
    info[o.point].noalias() += w * J.transpose() * J;
  }
  out.final_rmse_px = nobs ? std::sqrt(sq1 / nobs) : 0;
  const double s2 = options.pixel_noise_px * options.pixel_noise_px;
  out.point_covariance.assign(np, Eigen::Matrix3d::Zero());
  out.covariance_valid.assign(np, 0);
  for (int p = 0; p < np; ++p) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(info[p]);
    const Eigen::Vector3d ev = es.eigenvalues();
    // A point seen along (nearly) one ray has a singular information: no covariance.
    if (ev(0) <= 1e-12 * std::max(1.0, ev(2))) continue;
    out.point_covariance[p] =
        s2 * es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
    out.covariance_valid[p] = 1;
  }
  out.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace trailscope::depth_sfm
