#include "trailscope/eval/baseline_region.h"

#include <stdexcept>

namespace trailscope::eval {

bool BaselineRegionOptions::IsValid(std::string* error) const {
  if (!(width_fraction > 0.0 && width_fraction <= 1.0) ||
      !(height_fraction > 0.0 && height_fraction <= 1.0)) {
    if (error) *error = "width_fraction and height_fraction must be in (0, 1]";
    return false;
  }
  return true;
}

cv::Mat BaselineRegion(const cv::Size& image_size, const BaselineRegionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("BaselineRegionOptions: " + error);
  if (image_size.width <= 0 || image_size.height <= 0) {
    throw std::invalid_argument("BaselineRegion: image size must be positive");
  }
  const double w = image_size.width, h = image_size.height;
  const double a = 0.5 * options.width_fraction * w;   // semi-axis along u
  const double b = 0.5 * options.height_fraction * h;  // semi-axis along v
  // Continuous centre (W/2, H − b), shifted by −0.5 into pixel-centre coordinates.
  const double uc = 0.5 * w - 0.5;
  const double vc = h - b - 0.5;
  cv::Mat mask(image_size, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < image_size.height; ++v) {
    const double y = (v - vc) / b;
    uchar* row = mask.ptr<uchar>(v);
    for (int u = 0; u < image_size.width; ++u) {
      const double x = (u - uc) / a;
      if (x * x + y * y <= 1.0) row[u] = 255;
    }
  }
  return mask;
}

}  // namespace trailscope::eval
