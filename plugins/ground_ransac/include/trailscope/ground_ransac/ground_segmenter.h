// Ground plane and obstacle segmentation of one point cloud (paper §"Point Cloud Processing";
// algorithms.md "ground_ransac"): voxel grid → statistical outlier removal over a kd-tree →
// Difference of Normals + normal-direction test → RANSAC plane with normals → inliers, γ,
// obstacles. The public interface is plain Eigen; PCL lives only in ground_segmenter.cpp.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "trailscope/ground_ransac/geometry.h"
#include "trailscope/ground_ransac/keyframe_view.h"
#include "trailscope/ground_ransac/local_ground.h"
#include "trailscope/ground_ransac/neighbour_grid.h"
#include "trailscope/ground_ransac/voxel_grid.h"
#include "trailscope/types/point_label.h"

namespace trailscope::ground_ransac {

// How the distance options are read.
enum class DistanceUnits {
  // Each distance is a fraction of the cloud's median depth (median z in the camera frame). This is
  // the default: a monocular map has no metric scale, and LSD-SLAM normalises each keyframe to mean
  // inverse depth 1, so the paper's numbers (given in LSD's units) carry over unchanged to any
  // scale,
  // and a scene scaled by k gives the same labels and the plane with d scaled by k.
  kRelativeToMedianDepth,
  // Each distance is in the cloud's own units (metres for a metric source). Note: PCL's
  // normal-plane distance is normal_distance_weight·angle(rad) + (1 − weight)·distance, so in
  // absolute units the paper's weight 0.1 means "0.1 rad counts like 1.1 cm"; relative units keep
  // the paper's trade-off at any scale (ground_segmenter_test shows the conversion).
  kAbsolute,
};
const char* ToString(DistanceUnits units);

// How the outlier filter and the normal estimation find neighbours. Both give the same
// neighbourhoods (pinned by ground_segmenter_test); the grid is faster on voxel-grid output
// (docs/notes/2026-12-14-ground-ransac-options.md).
enum class NeighbourSearch {
  kGrid,    // NeighbourGrid (exact; k-nearest answers it cannot certify go to the kd-tree)
  kKdTree,  // PCL: pcl::StatisticalOutlierRemoval and pcl::KdTreeFLANN radius searches
};
const char* ToString(NeighbourSearch search);

// What an obstacle's height is measured from.
enum class ObstacleReference {
  kPlane,        // the RANSAC plane (the paper)
  kLocalGround,  // the ground around the point (local_ground.h): ground that undulates or bends
                 // away from the plane is not an obstacle
};
const char* ToString(ObstacleReference reference);

struct SegmenterOptions {
  DistanceUnits units = DistanceUnits::kRelativeToMedianDepth;

  // --- Filters ------------------------------------------------------------------------------
  double voxel_leaf = 0.02;  // algorithms.md: voxel grid leaf 0.02
  // algorithms.md: keep the point budget after the voxel grid around 20–30k points. When the voxel
  // grid leaves more, the leaf grows by sqrt(count/budget) (up to `max_leaf_growth_steps` times) so
  // the kd-tree stages stay within the time budget. 0 disables.
  int max_points_after_voxel = 30000;
  int max_leaf_growth_steps = 3;
  NeighbourSearch neighbour_search = NeighbourSearch::kGrid;
  int outlier_neighbours = 40;       // algorithms.md: statistical outlier removal k = 40
  double outlier_stddev_mult = 1.0;  // algorithms.md: σ multiplier 1.0
  // Points farther than this from the camera (z) are dropped before anything else; 0 keeps all.
  // Monocular maps hold a few points at huge depth (mismatches near the horizon).
  double max_depth = 0.0;

  // --- Ground candidates (Difference of Normals, Ioannou et al. 2012) -----------------------
  double don_small_radius = 0.02;  // algorithms.md
  double don_large_radius = 0.06;  // algorithms.md
  // A normal from a neighbourhood smaller than the voxel spacing has no points to fit: the small
  // radius is raised to at least this many (effective) voxel leaves.
  double min_radius_in_leaves = 1.5;
  int min_normal_neighbours = 4;  // points (incl. itself) needed for a normal
  double max_don = 0.25;          // algorithms.md: |DoN| = |n_small − n_large|/2 < 0.25 is flat
  double max_normal_angle_deg = 30.0;  // algorithms.md: candidate normals within 30° of up
  // Sparse clouds: normals are unreliable, DoN is skipped and the plane is fit on all points
  // (algorithms.md) with PCL's SACMODEL_PERPENDICULAR_PLANE (plane normal parallel to the axis).

  // --- Plane (PCL SACSegmentationFromNormals, SACMODEL_NORMAL_PARALLEL_PLANE) -----------------
  // Up in camera coordinates: −y tilted by mount_pitch_deg about x (CameraUpDirection), unless
  // `up_axis` is non-zero (e.g. (0, 0, 1) for a z-up aerial cloud); the axis the plane normal must
  // be parallel to.
  double mount_pitch_deg = 0.0;
  Eigen::Vector3d up_axis = Eigen::Vector3d::Zero();
  double plane_eps_angle_deg = 30.0;    // algorithms.md: ε angle 30°
  double normal_distance_weight = 0.1;  // algorithms.md
  double distance_threshold = 0.01;     // algorithms.md: RANSAC distance threshold
  int max_iterations = 100;             // algorithms.md: 100 iterations ...
  // ... "raise them if it misses": when no plane with min_plane_inliers is found, retry with the
  // iterations multiplied by this factor, up to iteration_retries times.
  int iteration_growth = 10;
  int iteration_retries = 1;
  double max_plane_tilt_deg = 30.0;  // a refined plane tilted more than this from up: "too steep"
  bool require_camera_above_plane = true;  // d > 0 (camera clouds); off for clouds from anywhere

  // --- Obstacles -----------------------------------------------------------------------------
  // υ (algorithms.md; erratum: height > γ + υ is an obstacle). Obstacles are taken from the cloud
  // after outlier removal (the paper's A'), not from the DoN-filtered ground candidates (A''):
  // A'' holds only flat up-facing surfaces, which would leave out every trunk and bush.
  double obstacle_margin = 0.07;
  // Heights above the plane (the paper) or above the local ground, with its grid options.
  ObstacleReference obstacle_reference = ObstacleReference::kLocalGround;
  LocalGroundOptions local_ground;

  // --- Failure thresholds --------------------------------------------------------------------
  int min_points = 50;         // finite points needed at all
  int min_plane_inliers = 30;  // RANSAC inliers needed for a plane
  // ... and the fraction of the ground candidates they must be. Without normals (sparse clouds) a
  // plane crossing a steep ground along a strip collects a few percent of the points: not ground.
  double min_plane_inlier_fraction = 0.1;
  // Ratio of the second to the largest eigenvalue of the cloud's scatter below which the points
  // are collinear (or a single point): no plane can be defined.
  double min_collinearity_ratio = 1e-6;

  bool IsValid(std::string* error) const;
};

enum class GroundStatus {
  kOk,
  kTooFewPoints,        // fewer than min_points finite (or after the filters)
  kDegenerateCloud,     // collinear points, or a median depth <= 0 in relative units
  kNoGroundCandidates,  // no point on a flat, up-facing surface (e.g. only a wall)
  kNoPlane,             // RANSAC found no plane within ε of up with enough inliers
  kPlaneTooSteep,       // refined plane tilted beyond max_plane_tilt_deg
  kCameraBelowPlane,    // d <= 0 with require_camera_above_plane
};
const char* ToString(GroundStatus status);

// Labels (trailscope/types/point_label.h): kFiltered, removed by the outlier filter (or the depth
// crop); kGround, |height| < γ, the paper's inlier set I (second stage); kObstacle, height > γ + υ
// (corrected eq.); kUnlabelled, kept but neither (between the bands, or below the plane).
struct LabelledPoint {
  Eigen::Vector3f position;
  PointLabel label;
};

// Thread CPU time per stage, ms.
struct SegmentationTimings {
  double voxel_ms = 0, outliers_ms = 0, normals_ms = 0, plane_ms = 0, classify_ms = 0;
  double total_ms = 0;
};

struct SegmentationResult {
  bool valid = false;
  GroundStatus status = GroundStatus::kTooFewPoints;
  std::string reason;  // human-readable, with the numbers that decided

  GroundPlane plane;                  // n·X + d = 0 in the input frame, n towards up
  double unit = 1.0;                  // length of one distance unit: median depth, or 1
  double effective_leaf = 0.0;        // voxel leaf actually used, in input units
  double mean_inlier_distance = 0.0;  // γ, input units
  double obstacle_threshold = 0.0;    // γ + υ, input units

  int input_points = 0, finite_points = 0, after_voxel = 0, after_outliers = 0;
  int ground_candidates = 0, ransac_inliers = 0, ground_points = 0, obstacle_points_count = 0;
  int ransac_iterations = 0;  // the iteration budget of the successful (or last) attempt

  std::vector<Eigen::Vector3f> obstacle_points;  // input frame
  // The filtered cloud: every voxel centroid with its label (kFiltered for outliers).
  std::vector<LabelledPoint> labelled;
  SegmentationTimings timings;
};

// Labels arbitrary points against a found plane with the same rule as the segmenter (e.g. the raw
// points of a keyframe for export, or a ground-truth-labelled cloud for evaluation).
PointLabel ClassifyPoint(const GroundPlane& plane, double gamma, double obstacle_threshold,
                         const Eigen::Vector3f& x);

class GroundSegmenter {
 public:
  explicit GroundSegmenter(const SegmenterOptions& options);  // throws on invalid options
  const SegmenterOptions& options() const { return options_; }

  // Segments a cloud in camera coordinates (or any frame with the configured up axis). NaN/Inf
  // points are ignored. `rng` drives RANSAC's sampling (same state + input ⇒ same result).
  // Not const: the segmenter keeps its working buffers from one call to the next (their memory,
  // never their contents), so one segmenter must not segment two clouds at once.
  SegmentationResult Segment(const std::vector<Eigen::Vector3f>& points, DepthDensity density,
                             std::mt19937_64* rng);

 private:
  SegmenterOptions options_;
  // Working memory of the per-keyframe passes over the ~10⁵–10⁶ raw points. Fresh buffers of
  // this size cost more in page faults than the passes themselves
  // (docs/notes/2026-12-14-ground-ransac-options.md).
  struct Buffers {
    std::vector<Eigen::Vector3f> points;  // finite, in units
    std::vector<float> z;                 // for the median depth
    VoxelGridScratch voxel;
    NeighbourGrid::Neighbourhoods neighbourhoods;  // radius r_large, on the voxel centroids
  };
  Buffers buffers_;
};

}  // namespace trailscope::ground_ransac
