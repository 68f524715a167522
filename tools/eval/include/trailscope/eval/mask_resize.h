// Bringing a binary mask to another size before comparing it (ground-truth masks are often stored
// at a different resolution from the frames a run emits).
//
// - kAreaThreshold (default): the mask is read as 0/1 coverage, resampled with cv::INTER_AREA
//   (each output pixel the fraction of its footprint covered — exact area averaging when
//   shrinking; OpenCV falls back to bilinear interpolation when enlarging) and kept where the
//   coverage is ≥ threshold (default 0.5).
// - kNearest: cv::INTER_NEAREST, each output pixel copies the input pixel at its centre's source.
// The output is CV_8UC1 with 255 inside, 0 outside; same size returns a binarised copy.
#pragma once

#include <opencv2/core.hpp>

namespace trailscope::eval {

enum class MaskResizeMethod { kAreaThreshold, kNearest };

struct MaskResizeOptions {
  MaskResizeMethod method = MaskResizeMethod::kAreaThreshold;
  // Minimum coverage for an output pixel to be inside (kAreaThreshold only); 0.5 keeps the area.
  double threshold = 0.5;
};

// Any non-zero input pixel is inside. Throws std::invalid_argument for an empty or non-CV_8UC1
// mask, an empty size, or a threshold outside (0, 1].
cv::Mat ResizeMask(const cv::Mat& mask, const cv::Size& size,
                   const MaskResizeOptions& options = {});

}  // namespace trailscope::eval
