#include "trailscope/eval/mask_resize.h"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace trailscope::eval {

cv::Mat ResizeMask(const cv::Mat& mask, const cv::Size& size, const MaskResizeOptions& options) {
  if (mask.empty() || mask.type() != CV_8UC1) {
    throw std::invalid_argument("ResizeMask: mask must be a non-empty CV_8UC1 image");
  }
  if (size.width <= 0 || size.height <= 0) {
    throw std::invalid_argument("ResizeMask: target size must be positive");
  }
  if (!(options.threshold > 0.0 && options.threshold <= 1.0)) {
    throw std::invalid_argument("ResizeMask: threshold must be in (0, 1]");
  }
  const cv::Mat binary = mask != 0;
  if (mask.size() == size) return binary;
  if (options.method == MaskResizeMethod::kNearest) {
    cv::Mat out;
    cv::resize(binary, out, size, 0, 0, cv::INTER_NEAREST);
    return out;
  }
  cv::Mat coverage, resized;
  binary.convertTo(coverage, CV_32F, 1.0 / 255.0);
  cv::resize(coverage, resized, size, 0, 0, cv::INTER_AREA);
  // A small tolerance so that exactly-half coverage (e.g. 2×2 → 1×1 with 2 pixels set) counts as
  // inside despite float rounding.
  return resized >= options.threshold - 1e-6;
}

}  // namespace trailscope::eval
