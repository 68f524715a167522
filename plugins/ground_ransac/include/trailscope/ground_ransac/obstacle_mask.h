// Obstacle points → image masks (paper §"Projection of obstacles in the camera plane"): a
// full-resolution mask graded by distance, a binary one, and the detector's 80x60 mask by area
// interpolation (obstacles inflate).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/ground_ransac/geometry.h"

namespace trailscope::ground_ransac {

struct MaskOptions {
  int detector_width = 80;  // algorithms.md: the detector's maps live at 80x60
  int detector_height = 60;
  // A detector cell is an obstacle when the fraction of its area covered by obstacle pixels
  // (cv::INTER_AREA) exceeds this. 0 = any obstacle pixel, which is the paper's "resized,
  // inflating obstacle regions".
  double detector_min_fraction = 0.0;
  // Each obstacle point stands for a voxel of side `footprint` (the voxel leaf): draw it as the
  // square that voxel covers in the image, half-side f·footprint/(2z) pixels, so a downsampled
  // surface projects without holes. false = one pixel a point (the paper's literal projection).
  bool splat_footprint = true;
  int max_splat_half_side_px = 12;  // caps the square of very near points
  // Points nearer than this fraction of `footprint` to the camera plane are not projected.
  double min_depth_in_footprints = 0.5;
  // Beyond the paper: when the image's own depth is given (keyframes), a footprint pixel where
  // that depth shows a surface clearly behind the obstacle voxel is not drawn: the camera saw
  // through there, so the square splat overhangs the obstacle's silhouette. "Clearly behind":
  // seen inverse depth + 2σ (its standard deviation, when a variance is given; the 2σ of the
  // paper's neighbour test) below 1/(z + seen_through_leaves·footprint). Two leaves: a voxel
  // centroid lies within half a leaf of its points and a tilted surface's depth changes by up to a
  // leaf across one footprint. With exact depth nearly every false-positive pixel of the keyframe
  // masks was such an overhang (docs/notes/2026-12-14-ground-ransac-options.md).
  bool clear_seen_through = true;
  double seen_through_leaves = 2.0;
  // For a dense depth map (every pixel with a surface in range has a depth) a pixel without depth
  // saw nothing in range (sky): with this set, it clears footprint pixels too. Semi-dense and
  // sparse maps leave most pixels without depth for want of texture, which says nothing. With
  // exact dense depth, the false positives left after the seen-through test were footprints
  // overhanging the sky (docs/notes/2026-12-14-ground-ransac-options.md).
  bool dense_missing_depth_is_free = true;

  bool IsValid(std::string* error) const;
};

struct ObstacleMask {
  cv::Mat depth;   // CV_32F full resolution: nearest obstacle depth (z), 0 = none
  cv::Mat graded;  // CV_8U: 255·z_nearest/z (nearest obstacle 255, twice as far 128), 0 none
  cv::Mat binary;  // CV_8U full resolution: 255 obstacle, 0 free
  cv::Mat detector_fraction;  // CV_32F detector size: obstacle area fraction of each cell
  cv::Mat detector;           // CV_8U detector size: 1 obstacle, 0 free (the detector's M)
  int points_projected = 0;   // points that landed inside the image
};

// Throws std::invalid_argument on an invalid camera or options, or footprint < 0, or when
// seen_inverse_depth (optional: the image's own inverse depth, CV_32F of the camera's size, NaN or
// <= 0 = none; seen_variance its variance, CV_32F of the same size, or null/empty) is malformed.
// seen_is_dense: the inverse depth is a dense map (see dense_missing_depth_is_free).
ObstacleMask RenderObstacleMask(const std::vector<Eigen::Vector3f>& points_cam, double footprint,
                                const PinholeCamera& camera, const MaskOptions& options,
                                const cv::Mat* seen_inverse_depth = nullptr,
                                const cv::Mat* seen_variance = nullptr, bool seen_is_dense = false);

}  // namespace trailscope::ground_ransac
