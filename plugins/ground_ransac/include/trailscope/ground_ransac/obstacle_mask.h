// Obstacle points → image masks (paper §"Projection of obstacles in the camera plane"): a
// full-resolution mask graded by distance, a binary one, and the detector's 80x60 mask by area
// interpolation (obstacles inflate).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "trailscope/ground_ransac/geometry.h"

namespace trailscope::ground {

struct MaskOptions {
  int detector_width = 80;   // algorithms.md: the detector's maps live at 80x60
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

  bool IsValid(std::string* error) const;
};

struct ObstacleMask {
  cv::Mat depth;              // CV_32F full resolution: nearest obstacle depth (z), 0 = none
  cv::Mat graded;             // CV_8U: 255·z_nearest/z (nearest obstacle 255, twice as far 128), 0 none
  cv::Mat binary;             // CV_8U full resolution: 255 obstacle, 0 free
  cv::Mat detector_fraction;  // CV_32F detector size: obstacle area fraction of each cell
  cv::Mat detector;           // CV_8U detector size: 1 obstacle, 0 free (the detector's M)
  int points_projected = 0;   // points that landed inside the image
};

// Throws std::invalid_argument on an invalid camera or options, or footprint < 0.
ObstacleMask RenderObstacleMask(const std::vector<Eigen::Vector3f>& points_cam, double footprint,
                                const PinholeCamera& camera, const MaskOptions& options);

}  // namespace trailscope::ground
