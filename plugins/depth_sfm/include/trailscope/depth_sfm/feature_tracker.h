// Features for the sparse SfM: FAST corners detected in buckets, tracked frame to frame with
// pyramidal Lucas-Kanade (OpenCV), with an optional forward-backward consistency check.
// Stateless apart from its options: the caller owns the tracks and the previous pyramid.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "trailscope/depth_sfm/sfm_options.h"

namespace trailscope::depth_sfm {

// The image pyramid KLT works on (built once per frame, reused as "previous" for the next one).
struct Pyramid {
  std::vector<cv::Mat> levels;
  bool empty() const { return levels.empty(); }
};

class FeatureTracker {
 public:
  explicit FeatureTracker(
      const FeatureOptions& options);  // throws std::invalid_argument if invalid

  Pyramid BuildPyramid(const cv::Mat& grey) const;

  // Tracks `prev` (pixels in the previous image) into the current one. `predicted` (same size, or
  // empty) seeds the search; `ok[i]` says whether track i survived (KLT status, min-eigenvalue,
  // image bounds and the forward-backward check).
  void Track(const Pyramid& previous, const Pyramid& current, const std::vector<cv::Point2f>& prev,
             const std::vector<cv::Point2f>& predicted, std::vector<cv::Point2f>* next,
             std::vector<unsigned char>* ok) const;

  // New FAST corners for the grid cells that hold fewer than their share of `existing` points,
  // strongest first, at least min_distance_px from every existing point and from each other.
  std::vector<cv::Point2f> Detect(const cv::Mat& grey,
                                  const std::vector<cv::Point2f>& existing) const;

  const FeatureOptions& options() const { return options_; }

 private:
  FeatureOptions options_;
};

}  // namespace trailscope::depth_sfm
