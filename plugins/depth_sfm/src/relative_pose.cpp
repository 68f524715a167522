#include "trailscope/depth_sfm/relative_pose.h"

#include <algorithm>
#include <memory>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac_problems/relative_pose/CentralRelativePoseSacProblem.hpp>
#include <sstream>

#include "opengv_seeding.h"
#include "trailscope/depth_sfm/triangulation.h"

namespace trailscope::depth_sfm {

namespace {
using Problem = opengv::sac_problems::relative_pose::CentralRelativePoseSacProblem;

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
}  // namespace

TwoViewResult InitializeTwoView(const std::vector<Eigen::Vector2d>& px_ref,
                                const std::vector<Eigen::Vector2d>& px_cur, const PinholeCamera& K,
                                const InitOptions& init, const TriangulationOptions& tri,
                                uint64_t seed) {
  if (px_ref.size() != px_cur.size())
    throw std::invalid_argument("initialize_two_view: px_ref and px_cur differ in size");
  TwoViewResult out;
  std::ostringstream why;
  const int n = static_cast<int>(px_ref.size());
  if (n < init.min_points) {
    why << "too few correspondences: " << n << " < " << init.min_points;
    out.reason = why.str();
    return out;
  }
  opengv::bearingVectors_t b_ref, b_cur;
  b_ref.reserve(n);
  b_cur.reserve(n);
  for (int i = 0; i < n; ++i) {
    b_ref.push_back(K.Bearing(px_ref[i].x(), px_ref[i].y()));
    b_cur.push_back(K.Bearing(px_cur[i].x(), px_cur[i].y()));
  }
  opengv::relative_pose::CentralRelativeAdapter adapter(b_ref, b_cur);
  auto problem = std::make_shared<Problem>(
      adapter,
      init.algorithm == RelativePoseAlgorithm::kNister ? Problem::NISTER : Problem::STEWENIUS,
      /*randomSeed=*/false);
  internal::SeedOpengvProblem(*problem, seed);
  opengv::sac::Ransac<Problem> ransac;
  ransac.sac_model_ = problem;
  // OpenGV's relative-pose distance sums the angular errors of both views.
  ransac.threshold_ = 2.0 * AngularThreshold(K, init.ransac_threshold_px);
  ransac.max_iterations_ = init.ransac_max_iterations;
  ransac.probability_ = init.ransac_probability;
  if (!ransac.computeModel(0)) {
    out.reason = "5-point RANSAC found no model";
    return out;
  }
  out.ransac_iterations = ransac.iterations_;
  // The minimal 5-point model is refined on its inliers (OpenGV's non-linear optimisation of the
  // relative pose, optimizeModelCoefficients), and the inliers re-selected with the refined model.
  opengv::transformation_t refined = ransac.model_coefficients_;
  problem->optimizeModelCoefficients(ransac.inliers_, ransac.model_coefficients_, refined);
  std::vector<int> inliers;
  problem->selectWithinDistance(refined, ransac.threshold_, inliers);
  if (refined.allFinite() && inliers.size() >= ransac.inliers_.size()) {
    ransac.model_coefficients_ = refined;
    ransac.inliers_ = inliers;
  }
  out.ransac_inliers = static_cast<int>(ransac.inliers_.size());
  const double ratio = static_cast<double>(out.ransac_inliers) / n;
  if (ratio < init.min_inlier_ratio) {
    why << "RANSAC inlier ratio " << ratio << " < " << init.min_inlier_ratio;
    out.reason = why.str();
    return out;
  }
  // OpenGV returns [R12 | t12]: rotation from viewpoint 2 to 1 and position of 2 seen from 1,
  // i.e. T_ref_cur.
  const opengv::transformation_t T = ransac.model_coefficients_;
  Eigen::Isometry3d T_ref_cur = Eigen::Isometry3d::Identity();
  T_ref_cur.linear() = T.leftCols<3>();
  T_ref_cur.translation() = T.col(3).normalized();
  const Eigen::Isometry3d T_cur_ref = T_ref_cur.inverse();

  std::vector<double> parallax, depth;
  for (int i : ransac.inliers_) {
    const std::vector<TriangulationView> views = {{Eigen::Isometry3d::Identity(), px_ref[i]},
                                                  {T_cur_ref, px_cur[i]}};
    // The parallax is tested on the median below, not per point: points near the epipole are fine.
    TriangulationOptions relaxed = tri;
    relaxed.min_parallax_deg = 0;
    const TriangulationResult t = Triangulate(views, K, relaxed);
    if (!t.ok()) continue;
    out.point_index.push_back(i);
    out.points_ref.push_back(t.X_world);
    parallax.push_back(t.parallax_deg);
    depth.push_back(t.X_world.z());
  }
  out.median_parallax_deg = Median(parallax);
  if (static_cast<int>(out.points_ref.size()) < init.min_points) {
    why << "too few triangulated points: " << out.points_ref.size() << " < " << init.min_points;
    out.reason = why.str();
    return out;
  }
  if (out.median_parallax_deg < init.min_median_parallax_deg) {
    why << "median parallax " << out.median_parallax_deg << " deg < "
        << init.min_median_parallax_deg << " deg (baseline too short or pure rotation)";
    out.reason = why.str();
    return out;
  }
  // Map scale: median depth 1 in the reference camera (like LSD-SLAM's mean inverse depth 1).
  const double s = 1.0 / Median(depth);
  for (Eigen::Vector3d& X : out.points_ref) X *= s;
  T_ref_cur.translation() *= s;
  out.T_ref_cur = T_ref_cur;
  out.ok = true;
  out.reason = "ok";
  return out;
}

}  // namespace trailscope::depth_sfm
