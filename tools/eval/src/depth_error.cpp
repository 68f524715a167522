#include "trailscope/eval/depth_error.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "trailscope/eval/statistics.h"

namespace trailscope::eval {

bool DepthErrorOptions::IsValid(std::string* error) const {
  if (!(min_gt_depth >= 0.0) || !(max_gt_depth > min_gt_depth)) {
    if (error) *error = "need 0 <= min_gt_depth < max_gt_depth";
    return false;
  }
  return true;
}

DepthErrorResult ComputeDepthError(const cv::Mat& estimated_inverse_depth, const cv::Mat& gt_depth,
                                   const DepthErrorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("DepthErrorOptions: " + error);
  if (estimated_inverse_depth.empty() || estimated_inverse_depth.type() != CV_32FC1) {
    throw std::invalid_argument("ComputeDepthError: inverse depth must be a CV_32FC1 image");
  }
  if (gt_depth.empty() || (gt_depth.type() != CV_32FC1 && gt_depth.type() != CV_64FC1)) {
    throw std::invalid_argument("ComputeDepthError: ground-truth depth must be CV_32F or CV_64F");
  }
  if (estimated_inverse_depth.size() != gt_depth.size()) {
    throw std::invalid_argument("ComputeDepthError: inverse depth and ground truth differ in size");
  }
  cv::Mat gt;
  gt_depth.convertTo(gt, CV_64F);

  DepthErrorResult out;
  out.pixels = static_cast<int>(gt.total());
  std::vector<double> idepth, depth;  // compared pixels
  for (int v = 0; v < gt.rows; ++v) {
    const float* e = estimated_inverse_depth.ptr<float>(v);
    const double* g = gt.ptr<double>(v);
    for (int u = 0; u < gt.cols; ++u) {
      const bool has_estimate = std::isfinite(e[u]) && e[u] > 0.0f;
      const bool has_truth = std::isfinite(g[u]) && g[u] > 0.0 && g[u] >= options.min_gt_depth &&
                             g[u] <= options.max_gt_depth;
      out.estimated_pixels += has_estimate;
      out.ground_truth_pixels += has_truth;
      if (has_estimate && has_truth) {
        idepth.push_back(e[u]);
        depth.push_back(g[u]);
      }
    }
  }
  out.compared_pixels = static_cast<int>(idepth.size());
  out.coverage = static_cast<double>(out.estimated_pixels) / out.pixels;
  out.gt_coverage = static_cast<double>(out.ground_truth_pixels) / out.pixels;
  if (idepth.empty()) {
    out.reason = "no pixel has both an estimate and ground truth";
    return out;
  }
  if (options.median_scale_alignment) {
    // d_gt / d_est = d_gt · idepth / s; its median is 1 for s = median(d_gt · idepth).
    std::vector<double> ratios(idepth.size());
    for (size_t i = 0; i < idepth.size(); ++i) ratios[i] = depth[i] * idepth[i];
    out.scale = Median(std::move(ratios));
  }
  std::vector<double> relative(idepth.size()), inverse(idepth.size());
  for (size_t i = 0; i < idepth.size(); ++i) {
    const double d_est = out.scale / idepth[i];
    relative[i] = std::fabs(d_est - depth[i]) / depth[i];
    inverse[i] = std::fabs(1.0 / d_est - 1.0 / depth[i]);
  }
  out.mean_relative_error = ComputeMeanStd(relative).mean;
  out.median_relative_error = Median(std::move(relative));
  out.median_inverse_depth_error = Median(std::move(inverse));
  out.valid = true;
  return out;
}

}  // namespace trailscope::eval
