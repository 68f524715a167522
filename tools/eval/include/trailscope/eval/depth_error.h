// Error of an estimated inverse-depth map (a keyframe's `_idepth.tiff`: 32-bit float, NaN = no
// estimate) against ground-truth depth (metres; 0, negative or NaN = none).
//
// Pixels with both: finite idepth > 0 and valid ground truth. The estimated depth is
// d_est = s / idepth with s = 1, or — with median_scale_alignment, for monocular maps whose scale
// is arbitrary — s = median(d_gt · idepth) over the compared pixels (the scale that makes the
// median ratio d_gt / d_est equal to 1). Reported: median and mean of |d_est − d_gt| / d_gt, and
// the median of |1/d_est − 1/d_gt| (inverse-depth error in 1/m after scaling).
// Coverage is the fraction of ALL pixels with an estimate (finite idepth > 0), as in
// keyframes.jsonl; gt_coverage the fraction with ground truth.
#pragma once

#include <limits>
#include <opencv2/core.hpp>
#include <string>

namespace trailscope::eval {

struct DepthErrorOptions {
  // Align the scale by the median ratio (monocular maps); false for metric depth sources.
  bool median_scale_alignment = true;
  // Ground-truth depths outside [min_gt_depth, max_gt_depth] are ignored (sensor range).
  double min_gt_depth = 0.0;
  double max_gt_depth = std::numeric_limits<double>::infinity();

  bool IsValid(std::string* error) const;
};

struct DepthErrorResult {
  bool valid = false;
  std::string reason;  // e.g. "no pixel has both an estimate and ground truth"
  int pixels = 0;      // image pixels
  int estimated_pixels = 0;
  int ground_truth_pixels = 0;
  int compared_pixels = 0;   // with both
  double coverage = 0.0;     // estimated_pixels / pixels
  double gt_coverage = 0.0;  // ground_truth_pixels / pixels
  double scale = 1.0;        // s applied to the estimated depth
  double median_relative_error = 0.0;
  double mean_relative_error = 0.0;
  double median_inverse_depth_error = 0.0;  // 1/m
};

// idepth and gt_depth: CV_32FC1 of the same size (gt may also be CV_64FC1); else
// std::invalid_argument. Coverage is filled in even when no pixel can be compared.
DepthErrorResult ComputeDepthError(const cv::Mat& estimated_inverse_depth, const cv::Mat& gt_depth,
                                   const DepthErrorOptions& options = {});

}  // namespace trailscope::eval
