// The only translation unit of ground_ransac that includes PCL (kd-tree, statistical outlier
// removal, sample consensus). PCL types never leave this file.
#include "trailscope/ground_ransac/ground_segmenter.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/console/print.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "stage_clock.h"
#include "trailscope/ground_ransac/neighbour_grid.h"
#include "trailscope/ground_ransac/voxel_grid.h"

namespace trailscope::ground_ransac {
namespace {

double MsSince(const StageClock& clock) { return clock.ElapsedMs(); }
constexpr double kDegToRad = M_PI / 180.0;

// First and second moments of a neighbourhood about its centre point (the six distinct entries of
// Σ p pᵀ, each the same sum of the same products as the full outer product's).
struct Moments {
  int count = 0;
  double sx = 0, sy = 0, sz = 0;
  double sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  void Add(double x, double y, double z) {
    ++count;
    sx += x, sy += y, sz += z;
    sxx += x * x, sxy += x * y, sxz += x * z;
    syy += y * y, syz += y * z, szz += z * z;
  }
};

// Covariance normal of a neighbourhood, oriented towards `up` (so both DoN scales agree on the
// sign). Returns false when the neighbourhood is too small or degenerate.
bool NormalFromMoments(const Moments& m, const Eigen::Vector3f& up, int min_points,
                       Eigen::Vector3f* normal) {
  if (m.count < min_points) return false;
  const Eigen::Vector3d mean = Eigen::Vector3d(m.sx, m.sy, m.sz) / m.count;
  Eigen::Matrix3d sum_sq;
  sum_sq << m.sxx, m.sxy, m.sxz, m.sxy, m.syy, m.syz, m.sxz, m.syz, m.szz;
  const Eigen::Matrix3d cov = sum_sq / m.count - mean * mean.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  const Eigen::Vector3d ev = solver.eigenvalues();  // increasing
  if (!(ev[1] > 0.0)) return false;                 // collinear neighbourhood: no normal
  Eigen::Vector3f n = solver.eigenvectors().col(0).cast<float>().normalized();
  if (n.dot(up) < 0.0f) n = -n;
  *normal = n;
  return true;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const std::vector<Eigen::Vector3f>& pts) {
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) (*cloud)[i].getVector3fMap() = pts[i];
  return cloud;
}

// PCL's statistical outlier rule (Rusu et al. 2008): keep a point when its mean distance to its k
// nearest neighbours is <= mean + mult·stddev of those means over the cloud (sample stddev).
std::vector<char> StatisticalInliers(const std::vector<double>& mean_distances, double mult) {
  double sum = 0.0, sq_sum = 0.0;
  int valid = 0;
  for (double d : mean_distances)
    if (std::isfinite(d)) {
      sum += d;
      sq_sum += d * d;
      ++valid;
    }
  std::vector<char> keep(mean_distances.size(), 0);
  if (valid < 2) return keep;
  const double mean = sum / valid;
  const double variance = (sq_sum - sum * sum / valid) / (valid - 1);
  const double threshold = mean + mult * std::sqrt(std::max(variance, 0.0));
  for (size_t i = 0; i < mean_distances.size(); ++i)
    keep[i] = std::isfinite(mean_distances[i]) && mean_distances[i] <= threshold;
  return keep;
}

}  // namespace

const char* ToString(DistanceUnits units) {
  return units == DistanceUnits::kAbsolute ? "absolute" : "relative_to_median_depth";
}

const char* ToString(NeighbourSearch search) {
  return search == NeighbourSearch::kKdTree ? "kd_tree" : "grid";
}

const char* ToString(GroundStatus status) {
  switch (status) {
    case GroundStatus::kOk:
      return "ok";
    case GroundStatus::kTooFewPoints:
      return "too few points";
    case GroundStatus::kDegenerateCloud:
      return "degenerate cloud";
    case GroundStatus::kNoGroundCandidates:
      return "no ground candidates";
    case GroundStatus::kNoPlane:
      return "no plane";
    case GroundStatus::kPlaneTooSteep:
      return "plane too steep";
    case GroundStatus::kCameraBelowPlane:
      return "camera below plane";
  }
  return "unknown";
}

bool SegmenterOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(voxel_leaf)) return fail("voxel_leaf must be > 0");
  if (max_points_after_voxel < 0) return fail("max_points_after_voxel must be >= 0");
  if (max_leaf_growth_steps < 0) return fail("max_leaf_growth_steps must be >= 0");
  if (outlier_neighbours < 1) return fail("outlier_neighbours must be >= 1");
  if (!positive(outlier_stddev_mult)) return fail("outlier_stddev_mult must be > 0");
  if (!(max_depth >= 0.0)) return fail("max_depth must be >= 0 (0 = no limit)");
  if (!positive(don_small_radius) || !positive(don_large_radius) ||
      don_large_radius <= don_small_radius)
    return fail("DoN radii must be > 0 with don_large_radius > don_small_radius");
  if (!(min_radius_in_leaves >= 0.0)) return fail("min_radius_in_leaves must be >= 0");
  if (min_normal_neighbours < 3) return fail("min_normal_neighbours must be >= 3");
  if (!(max_don > 0.0 && max_don <= 1.0)) return fail("max_don must be in (0, 1]");
  if (!(max_normal_angle_deg > 0.0 && max_normal_angle_deg <= 90.0))
    return fail("max_normal_angle_deg must be in (0, 90]");
  if (!std::isfinite(mount_pitch_deg) || std::abs(mount_pitch_deg) >= 90.0)
    return fail("mount_pitch_deg must be in (-90, 90)");
  if (!up_axis.allFinite()) return fail("up_axis must be finite (zero = camera up)");
  if (!(plane_eps_angle_deg > 0.0 && plane_eps_angle_deg < 90.0))
    return fail("plane_eps_angle_deg must be in (0, 90)");
  if (!(normal_distance_weight >= 0.0 && normal_distance_weight <= 1.0))
    return fail("normal_distance_weight must be in [0, 1]");
  if (!positive(distance_threshold)) return fail("distance_threshold must be > 0");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (iteration_growth < 1 || iteration_retries < 0)
    return fail("iteration_growth must be >= 1 and iteration_retries >= 0");
  if (!(max_plane_tilt_deg > 0.0 && max_plane_tilt_deg <= 90.0))
    return fail("max_plane_tilt_deg must be in (0, 90]");
  if (!(obstacle_margin >= 0.0) || !std::isfinite(obstacle_margin))
    return fail("obstacle_margin must be >= 0");
  if (min_points < 3) return fail("min_points must be >= 3");
  if (std::string why; !local_ground.IsValid(&why)) return fail(why.c_str());
  if (min_plane_inliers < 3) return fail("min_plane_inliers must be >= 3");
  if (!(min_plane_inlier_fraction >= 0.0 && min_plane_inlier_fraction <= 1.0))
    return fail("min_plane_inlier_fraction must be in [0, 1]");
  if (!(min_collinearity_ratio >= 0.0)) return fail("min_collinearity_ratio must be >= 0");
  return true;
}

const char* ToString(ObstacleReference reference) {
  switch (reference) {
    case ObstacleReference::kPlane:
      return "plane";
    case ObstacleReference::kLocalGround:
      return "local_ground";
  }
  return "?";
}

PointLabel ClassifyPoint(const GroundPlane& plane, double gamma, double obstacle_threshold,
                         const Eigen::Vector3f& x) {
  const double h = plane.SignedHeight(x.cast<double>());
  if (h > obstacle_threshold) return PointLabel::kObstacle;  // erratum-corrected paper eq.
  if (std::abs(h) < gamma) return PointLabel::kGround;       // paper: I = {d(p, π) < γ}
  return PointLabel::kUnlabelled;
}

GroundSegmenter::GroundSegmenter(const SegmenterOptions& options) : options_(options) {
  // PCL reports "no model found" and similar algorithm outcomes on stderr, hundreds of lines per
  // run; here they are data in the result's status and reason. Only PCL's fatal messages stay on.
  // (PCL's verbosity is process-wide; every GroundSegmenter sets it the same way.)
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("SegmenterOptions: " + error);
}

SegmentationResult GroundSegmenter::Segment(const std::vector<Eigen::Vector3f>& points,
                                            DepthDensity density, std::mt19937_64* rng) {
  if (rng == nullptr) throw std::invalid_argument("GroundSegmenter::Segment: rng is null");
  const SegmenterOptions& o = options_;
  const StageClock t_start;
  SegmentationResult r;
  r.input_points = static_cast<int>(points.size());
  auto finish = [&](GroundStatus status, std::string reason) {
    r.status = status;
    r.valid = status == GroundStatus::kOk;
    r.reason = std::move(reason);
    r.timings.total_ms = MsSince(t_start);
    return r;
  };

  // --- Finite points, unit of length ----------------------------------------------------------
  std::vector<Eigen::Vector3f>& pts = buffers_.points;
  pts.clear();
  pts.reserve(points.size());
  for (const Eigen::Vector3f& p : points)
    if (p.allFinite()) pts.push_back(p);
  r.finite_points = static_cast<int>(pts.size());
  if (r.finite_points < o.min_points) {
    std::ostringstream os;
    os << "too few points: " << r.finite_points << " finite of " << r.input_points << " (need "
       << o.min_points << ")";
    return finish(GroundStatus::kTooFewPoints, os.str());
  }
  if (o.units == DistanceUnits::kRelativeToMedianDepth) {
    std::vector<float>& z = buffers_.z;
    z.resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) z[i] = pts[i].z();
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    r.unit = z[z.size() / 2];
    if (!(r.unit > 0.0))
      return finish(GroundStatus::kDegenerateCloud,
                    "degenerate cloud: median depth <= 0, relative units need points in front of "
                    "the camera (use absolute units for clouds from elsewhere)");
  }
  // From here on the cloud is in units of `unit`, so every option is used literally.
  const float inv_unit = static_cast<float>(1.0 / r.unit);
  {
    size_t kept = 0;
    for (const Eigen::Vector3f& p : pts) {
      const Eigen::Vector3f q = p * inv_unit;
      if (o.max_depth > 0.0 && q.z() > o.max_depth) continue;
      pts[kept++] = q;
    }
    pts.resize(kept);
  }
  if (static_cast<int>(pts.size()) < o.min_points) {
    std::ostringstream os;
    os << "too few points: " << pts.size() << " within max_depth " << o.max_depth;
    return finish(GroundStatus::kTooFewPoints, os.str());
  }
  {
    // Collinearity: the scatter's second eigenvalue vanishes for points on a line.
    // (Scalar sums: the same additions as Eigen's mean and Σ q qᵀ, without a 3x3 temporary per
    // point.)
    double mx = 0.0, my = 0.0, mz = 0.0;
    for (const Eigen::Vector3f& p : pts) mx += p.x(), my += p.y(), mz += p.z();
    const Eigen::Vector3d mean = Eigen::Vector3d(mx, my, mz) / static_cast<double>(pts.size());
    double cxx = 0, cxy = 0, cxz = 0, cyy = 0, cyz = 0, czz = 0;
    for (const Eigen::Vector3f& p : pts) {
      const double x = p.x() - mean.x(), y = p.y() - mean.y(), z = p.z() - mean.z();
      cxx += x * x, cxy += x * y, cxz += x * z, cyy += y * y, cyz += y * z, czz += z * z;
    }
    Eigen::Matrix3d cov;
    cov << cxx, cxy, cxz, cxy, cyy, cyz, cxz, cyz, czz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(cov / static_cast<double>(pts.size()));
    const Eigen::Vector3d ev = solver.eigenvalues();
    if (!(ev[2] > 0.0) || ev[1] <= o.min_collinearity_ratio * ev[2]) {
      std::ostringstream os;
      os << "degenerate cloud: points are collinear (scatter eigenvalues " << ev[0] << ", " << ev[1]
         << ", " << ev[2] << ")";
      return finish(GroundStatus::kDegenerateCloud, os.str());
    }
  }

  // --- Voxel grid, with the point budget ------------------------------------------------------
  StageClock t0;
  double leaf = o.voxel_leaf;
  VoxelGridResult voxels = VoxelGridDownsample(pts, leaf, false, &buffers_.voxel);
  for (int step = 0; voxels.ok && o.max_points_after_voxel > 0 &&
                     step<o.max_leaf_growth_steps&& static_cast<int>(voxels.centroids.size())> o
                         .max_points_after_voxel;
       ++step) {
    // Surfaces: count ∝ leaf⁻². The 5% extra makes one growth step enough in practice (each
    // step is a full pass over the union).
    constexpr double kGrowthMargin = 1.05;
    leaf *= kGrowthMargin *
            std::sqrt(static_cast<double>(voxels.centroids.size()) / o.max_points_after_voxel);
    // Re-grid the centroids with their point counts, not the raw union (10x fewer points; each
    // coarse voxel gets the weighted mean of the fine centroids inside it).
    const std::vector<Eigen::Vector3f> fine = std::move(voxels.centroids);
    const std::vector<double> weights = std::move(voxels.weights);
    voxels = VoxelGridDownsampleWeighted(fine, weights, leaf, &buffers_.voxel);
  }
  r.timings.voxel_ms = MsSince(t0);
  r.effective_leaf = leaf * r.unit;
  if (!voxels.ok) return finish(GroundStatus::kDegenerateCloud, voxels.reason);
  r.after_voxel = static_cast<int>(voxels.centroids.size());
  if (r.after_voxel < o.min_points) {
    std::ostringstream os;
    os << "too few points: " << r.after_voxel << " after the voxel grid (leaf " << leaf
       << " units), need " << o.min_points;
    return finish(GroundStatus::kTooFewPoints, os.str());
  }

  // Neighbourhood radii of the Difference of Normals (needed now: the grid's cell is the large
  // one). A radius below the voxel spacing holds no points to fit a normal to: raise the small one
  // to min_radius_in_leaves leaves and keep the two scales' ratio.
  const double r_small = std::max(o.don_small_radius, o.min_radius_in_leaves * leaf);
  const double r_large = o.don_large_radius * (r_small / o.don_small_radius);

  // --- Statistical outlier removal over a kd-tree or the exact grid ---------------------------
  t0.Restart();
  const std::vector<Eigen::Vector3f>& voxel_pts = voxels.centroids;
  const int k = std::min(o.outlier_neighbours, r.after_voxel - 1);
  std::vector<char> is_kept;
  constexpr int kSearchRing = 2;
  std::optional<NeighbourGrid> grid;  // kGrid: cells of r_large / kSearchRing, on voxel_pts
  if (o.neighbour_search == NeighbourSearch::kKdTree) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(ToPcl(voxel_pts));
    sor.setMeanK(k);
    sor.setStddevMulThresh(o.outlier_stddev_mult);
    pcl::Indices kept_idx;
    sor.filter(kept_idx);
    is_kept.assign(voxel_pts.size(), 0);
    for (int i : kept_idx) is_kept[i] = 1;
  } else {
    // One grid at the large DoN radius serves the outlier filter and both normal scales (on voxel
    // output the 40 nearest lie within ~3.6 leaves on a surface, inside r_large = 4.5 leaves, so
    // nearly every k-nearest answer comes from a point's own block; the grid answers the rest
    // exactly with wider blocks). Cells of r_large / kSearchRing, blocks of (2·kSearchRing + 1)³.
    grid.emplace(voxel_pts, r_large / kSearchRing, kSearchRing);
    const std::vector<double> mean_distances = grid->MeanKnnDistances(k, &buffers_.neighbourhoods);
    is_kept = StatisticalInliers(mean_distances, o.outlier_stddev_mult);
  }
  std::vector<Eigen::Vector3f> kept_pts;
  kept_pts.reserve(voxel_pts.size());
  for (size_t i = 0; i < voxel_pts.size(); ++i)
    if (is_kept[i]) kept_pts.push_back(voxel_pts[i]);
  r.timings.outliers_ms = MsSince(t0);
  r.after_outliers = static_cast<int>(kept_pts.size());
  if (r.after_outliers < o.min_points) {
    std::ostringstream os;
    os << "too few points: " << r.after_outliers << " after outlier removal, need " << o.min_points;
    return finish(GroundStatus::kTooFewPoints, os.str());
  }
  const auto cloud = ToPcl(kept_pts);

  const Eigen::Vector3f up = (o.up_axis.squaredNorm() > 0.0 ? o.up_axis.normalized()
                                                            : CameraUpDirection(o.mount_pitch_deg))
                                 .cast<float>();

  // --- Ground candidates: Difference of Normals + normal within max_normal_angle of up --------
  t0.Restart();
  auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>>();
  normals->resize(cloud->size());
  for (auto& nrm : *normals)
    nrm.getNormalVector3fMap().setConstant(std::numeric_limits<float>::quiet_NaN());
  std::vector<char> is_candidate(cloud->size(), 0);
  const bool use_normals = density != DepthDensity::kSparse;
  if (use_normals) {
    const float r_small_sq = static_cast<float>(r_small * r_small);
    const float cos_max = static_cast<float>(std::cos(o.max_normal_angle_deg * kDegToRad));
    // i indexes kept_pts; for_each_neighbour(f) calls f(point, squared distance) for each
    // neighbour within r_large among the kept points (itself included).
    auto visit = [&](int i, const auto& for_each_neighbour) {
      const Eigen::Vector3f& c = kept_pts[i];
      // Both scales from one neighbourhood: the small one is the part within r_small. Two loops
      // (ten running sums each fit the registers; twenty in one loop spilled to the stack).
      Moments large, small;
      for_each_neighbour([&](const Eigen::Vector3f& p, float) {
        const Eigen::Vector3f q = p - c;
        large.Add(q.x(), q.y(), q.z());
      });
      Eigen::Vector3f n_large, n_small;
      if (!NormalFromMoments(large, up, o.min_normal_neighbours, &n_large)) return;
      (*normals)[i].getNormalVector3fMap() = n_large;
      if (n_large.dot(up) < cos_max) return;  // not facing up: no candidate, whatever its DoN
      for_each_neighbour([&](const Eigen::Vector3f& p, float sq) {
        if (sq > r_small_sq) return;
        const Eigen::Vector3f q = p - c;
        small.Add(q.x(), q.y(), q.z());
      });
      if (!NormalFromMoments(small, up, o.min_normal_neighbours, &n_small)) return;
      const float don = 0.5f * (n_small - n_large).norm();  // Ioannou et al.: Δn = (n_s − n_l)/2
      if (don < o.max_don) is_candidate[i] = 1;
    };
    if (o.neighbour_search == NeighbourSearch::kKdTree) {
      pcl::KdTreeFLANN<pcl::PointXYZ> tree(/*sorted=*/false);
      tree.setInputCloud(cloud);
      pcl::Indices idx;
      std::vector<float> sq;
      for (size_t i = 0; i < cloud->size(); ++i) {
        tree.radiusSearch((*cloud)[i], r_large, idx, sq);
        visit(static_cast<int>(i), [&](const auto& f) {
          for (size_t j = 0; j < idx.size(); ++j) f(kept_pts[idx[j]], sq[j]);
        });
      }
    } else {
      // The grid of the outlier stage, restricted to the points it kept (the same sets a radius
      // search on the filtered cloud returns).
      std::vector<int> kept_index(voxel_pts.size(), -1);
      for (size_t i = 0, c = 0; i < voxel_pts.size(); ++i)
        if (is_kept[i]) kept_index[i] = static_cast<int>(c++);
      const NeighbourGrid::Neighbourhoods& nb = buffers_.neighbourhoods;
      // Each point's normals and candidate flag are its own (its neighbours visited in the same
      // order whatever the split), so the points may run in parallel (--threads): same result
      // for every thread count (normals_ms, the calling thread's CPU, then counts its share only).
      cv::parallel_for_(cv::Range(0, static_cast<int>(voxel_pts.size())), [&](const cv::Range& rg) {
        for (int i = rg.start; i < rg.end; ++i) {
          if (kept_index[i] < 0) continue;
          visit(kept_index[i], [&](const auto& f) {
            for (int j = nb.begin[i]; j < nb.end[i]; ++j)
              if (is_kept[nb.index[j]]) f(voxel_pts[nb.index[j]], nb.sq[j]);
          });
        }
      });
    }
  } else {
    std::fill(is_candidate.begin(), is_candidate.end(), 1);
  }
  pcl::Indices candidates;
  for (size_t i = 0; i < is_candidate.size(); ++i)
    if (is_candidate[i]) candidates.push_back(static_cast<int>(i));
  r.timings.normals_ms = MsSince(t0);
  r.ground_candidates = static_cast<int>(candidates.size());
  if (r.ground_candidates < o.min_plane_inliers) {
    std::ostringstream os;
    os << "no ground candidates: " << r.ground_candidates << " of " << r.after_outliers
       << " points lie on flat surfaces facing up within " << o.max_normal_angle_deg
       << " deg (need " << o.min_plane_inliers << ")";
    return finish(GroundStatus::kNoGroundCandidates, os.str());
  }

  // --- RANSAC plane ----------------------------------------------------------------------------
  t0.Restart();
  // PCL's sampler has a fixed seed; shuffling the candidate order with our seeded generator makes
  // the samples (and so the result) a deterministic function of the caller's seed.
  auto shuffled = std::make_shared<pcl::Indices>(candidates);
  std::shuffle(shuffled->begin(), shuffled->end(), *rng);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  const int min_inliers =
      std::max(o.min_plane_inliers,
               static_cast<int>(std::ceil(o.min_plane_inlier_fraction * r.ground_candidates)));
  int iterations = o.max_iterations;
  for (int attempt = 0; attempt <= o.iteration_retries; ++attempt) {
    inliers.indices.clear();
    coefficients.values.clear();
    r.ransac_iterations = iterations;
    if (use_normals) {
      pcl::SACSegmentationFromNormals<pcl::PointXYZ, pcl::Normal> seg;
      // Normal-constrained plane: inliers need a small weighted point + normal-angle distance,
      // and the plane normal must be within ε of the axis (pinned by ground_segmenter_test).
      seg.setModelType(pcl::SACMODEL_NORMAL_PARALLEL_PLANE);
      seg.setNormalDistanceWeight(o.normal_distance_weight);
      seg.setInputNormals(normals);
      seg.setMethodType(pcl::SAC_RANSAC);
      seg.setOptimizeCoefficients(true);
      seg.setAxis(up);
      seg.setEpsAngle(o.plane_eps_angle_deg * kDegToRad);
      seg.setDistanceThreshold(o.distance_threshold);
      seg.setMaxIterations(iterations);
      seg.setInputCloud(cloud);
      seg.setIndices(shuffled);
      seg.segment(inliers, coefficients);
    } else {
      pcl::SACSegmentation<pcl::PointXYZ> seg;
      // PCL's "perpendicular plane" = plane perpendicular to the axis, i.e. normal parallel to it.
      seg.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
      seg.setMethodType(pcl::SAC_RANSAC);
      seg.setOptimizeCoefficients(true);
      seg.setAxis(up);
      seg.setEpsAngle(o.plane_eps_angle_deg * kDegToRad);
      seg.setDistanceThreshold(o.distance_threshold);
      seg.setMaxIterations(iterations);
      seg.setInputCloud(cloud);
      seg.setIndices(shuffled);
      seg.segment(inliers, coefficients);
    }
    if (coefficients.values.size() == 4 && static_cast<int>(inliers.indices.size()) >= min_inliers)
      break;
    iterations *= o.iteration_growth;
  }
  r.timings.plane_ms = MsSince(t0);
  r.ransac_inliers = static_cast<int>(inliers.indices.size());
  if (coefficients.values.size() != 4 || r.ransac_inliers < min_inliers) {
    std::ostringstream os;
    os << "no plane: RANSAC found " << r.ransac_inliers << " inliers within "
       << o.plane_eps_angle_deg << " deg of up among " << r.ground_candidates
       << " candidates (need " << min_inliers << ", " << r.ransac_iterations << " iterations)";
    return finish(GroundStatus::kNoPlane, os.str());
  }
  Eigen::Vector3d n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  double d = coefficients.values[3];
  const double norm = n.norm();
  if (!(norm > 0.0) || !std::isfinite(d))
    return finish(GroundStatus::kNoPlane, "no plane: RANSAC returned a degenerate model");
  n /= norm;
  d /= norm;
  if (n.dot(up.cast<double>()) < 0.0) {
    n = -n;
    d = -d;
  }
  r.plane.n = n;
  r.plane.d = d * r.unit;
  const double tilt_deg = std::acos(std::clamp(n.dot(up.cast<double>()), -1.0, 1.0)) / kDegToRad;
  if (tilt_deg > o.max_plane_tilt_deg) {
    std::ostringstream os;
    os << "plane too steep: " << tilt_deg << " deg from up (max " << o.max_plane_tilt_deg << ")";
    return finish(GroundStatus::kPlaneTooSteep, os.str());
  }
  if (o.require_camera_above_plane && !(d > 0.0)) {
    std::ostringstream os;
    os << "camera below plane: d = " << r.plane.d << " (require_camera_above_plane)";
    return finish(GroundStatus::kCameraBelowPlane, os.str());
  }

  // --- Inliers (two stages), obstacles, labels ------------------------------------------------
  t0.Restart();
  const GroundPlane plane_units{n, d};
  double gamma = 0.0;  // γ: mean distance of the RANSAC inliers I0 to the plane
  for (int i : inliers.indices)
    gamma += std::abs(plane_units.SignedHeight((*cloud)[i].getVector3fMap().cast<double>()));
  gamma /= r.ransac_inliers;
  const double threshold = gamma + o.obstacle_margin;
  r.mean_inlier_distance = gamma * r.unit;
  r.obstacle_threshold = threshold * r.unit;
  r.labelled.reserve(voxel_pts.size());
  const float unit_f = static_cast<float>(r.unit);
  // Heights are measured from the plane, or from the local ground (a height above the plane per
  // kept point, in kept_pts order).
  std::vector<float> local_ground;
  if (o.obstacle_reference == ObstacleReference::kLocalGround) {
    std::vector<float> heights(kept_pts.size());
    for (size_t i = 0; i < kept_pts.size(); ++i)
      heights[i] = static_cast<float>(plane_units.SignedHeight(kept_pts[i].cast<double>()));
    local_ground = LocalGroundHeights(kept_pts, heights, plane_units, o.local_ground);
  }
  for (size_t i = 0, kept_i = 0; i < voxel_pts.size(); ++i) {
    const Eigen::Vector3f& p = voxel_pts[i];
    if (!is_kept[i]) {
      r.labelled.push_back({p * unit_f, PointLabel::kFiltered});
      continue;
    }
    const GroundPlane reference =
        local_ground.empty() ? plane_units
                             : GroundPlane{plane_units.n, plane_units.d - local_ground[kept_i]};
    ++kept_i;
    const PointLabel label = ClassifyPoint(reference, gamma, threshold, p);
    r.labelled.push_back({p * unit_f, label});
    if (label == PointLabel::kObstacle) r.obstacle_points.push_back(p * unit_f);
    if (label == PointLabel::kGround) ++r.ground_points;
  }
  r.obstacle_points_count = static_cast<int>(r.obstacle_points.size());
  r.timings.classify_ms = MsSince(t0);
  std::ostringstream os;
  os << "ok: plane from " << r.ransac_inliers << " inliers, " << r.ground_points << " ground, "
     << r.obstacle_points_count << " obstacle points";
  return finish(GroundStatus::kOk, os.str());
}

}  // namespace trailscope::ground_ransac
