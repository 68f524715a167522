// The fixed "baseline to beat" of conventions.md: an ellipse at the bottom-centre of the image,
// 1/4 of the width wide and 1/3 of the height tall, scored by the same trail-success rule.
//
// Reading chosen for "centred at the bottom-centre": the ellipse sits on the bottom edge, wholly
// inside the image — a fair "the trail is in front of me, at my feet" guess. In continuous image
// coordinates (the image spanning [0, W] × [0, H]) its centre is (W/2, H − H/6) with semi-axes
// a = W/8 and b = H/6, so it touches the bottom edge and reaches up to H − H/3. In the pixel-centre
// coordinates of conventions.md ((0, 0) = centre of the top-left pixel) that centre is
// (W/2 − 0.5, H − H/6 − 0.5). Pixel (u, v) is inside when ((u − uc)/a)² + ((v − vc)/b)² ≤ 1.
// (Centring the ellipse ON the bottom row instead would put half of it outside the image and make
// the baseline a flat half-ellipse of 1/6 of the height.)
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace trailscope::eval {

struct BaselineRegionOptions {
  // Ellipse width as a fraction of the image width (conventions.md: 1/4).
  double width_fraction = 0.25;
  // Ellipse height as a fraction of the image height (conventions.md: 1/3).
  double height_fraction = 1.0 / 3.0;

  bool IsValid(std::string* error) const;
};

// The baseline hypothesis mask (CV_8UC1, 255 inside) for an image of the given size.
// Throws std::invalid_argument for an empty size or invalid options.
cv::Mat BaselineRegion(const cv::Size& image_size, const BaselineRegionOptions& options = {});

}  // namespace trailscope::eval
