// Principal axis of the non-zero pixels of a binary mask (second moments of the region).
//
// Each pixel is treated as a unit square centred on its (u, v) coordinate, so 1/12 is added to both
// variances (the second moment of a unit square about its centre). With that, an axis-aligned w×h
// rectangle has axis_ratio exactly max(w, h)/min(w, h), and a one-pixel-wide line has a finite
// ratio.
//
// Direction follows conventions.md ("direction_rad"): the angle of the major axis measured from
// image-up (−v) towards image-right (+u), in (−π/2, π/2]. A vertical band has direction 0, a band
// from bottom-left to top-right +π/4, a horizontal band π/2.
#pragma once

#include <opencv2/core.hpp>

namespace trailscope::eval {

struct PrincipalAxis {
  bool valid = false;          // false when the mask has no non-zero pixel
  int pixel_count = 0;         // number of non-zero pixels
  double centroid_u = 0.0;     // mean column
  double centroid_v = 0.0;     // mean row
  double direction_rad = 0.0;  // major axis, conventions.md angle, (−π/2, π/2]
  double major_std = 0.0;      // standard deviation along the major axis (px)
  double minor_std = 0.0;      // standard deviation along the minor axis (px)
  double axis_ratio = 1.0;     // major_std / minor_std (≥ 1); 1 for an isotropic region
};

// Second moments of the non-zero pixels of an 8-bit single-channel mask.
// Throws std::invalid_argument for an empty or non-CV_8UC1 mask.
PrincipalAxis ComputePrincipalAxis(const cv::Mat& mask);

// Wraps an axis angle into (−π/2, π/2].
double WrapAxisAngle(double angle_rad);

// Angle between two undirected axes given as conventions.md angles, in [0, π/2].
double AxisAngleDifference(double a_rad, double b_rad);

}  // namespace trailscope::eval
