// The trail model: a wedge (trapezoid) in the image, from an apex where the trail vanishes towards
// the horizon down to the bottom row, where it is widest. A trail of roughly constant width on
// roughly flat ground, seen by a forward-looking camera, projects to such a shape; a curving or
// offset trail shifts the apex and the bottom edge, which may lie outside the image.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace trailscope::trail_wedge {

// All coordinates in working pixels (FeatureImage's size; (0,0) the top-left pixel's centre).
struct Wedge {
  double apex_u = 0, apex_v = 0;             // apex; apex_v may be above the image (< 0)
  double bottom_left = 0, bottom_right = 0;  // the wedge's edges at v = height (the bottom edge)

  // The wedge's interior edges at row v (v >= apex_v), for an image `height` rows tall.
  double LeftAt(double v, int height) const;
  double RightAt(double v, int height) const;
  double BottomCentre() const { return 0.5 * (bottom_left + bottom_right); }
  double BottomWidth() const { return bottom_right - bottom_left; }
  Wedge Scaled(double sx, double sy) const;  // the same wedge in an image scaled by sx, sy
};

// Which part of the wedge is written out as the trail region: the rows below
// apex + top·(bottom − apex), and there the central `width` fraction of the interior. A narrower,
// lower region than the whole wedge keeps the hypothesis on the trail where the wedge's edges are
// least certain (its apex, its borders).
struct RegionOptions {
  double width = 0.4;
  double top = 0.3;
  bool IsValid(std::string* why) const;
};

// The region as a 0/255 CV_8U mask of `size`, for a wedge given in working pixels of a
// `work_size` image (so the mask can be drawn at any size, e.g. the input frame's).
cv::Mat RasteriseRegion(const Wedge& wedge, cv::Size work_size, const RegionOptions& options,
                        cv::Size size);

// The wedge whose region (as RasteriseRegion draws it with `options`) best matches `region`
// (CV_8U, nonzero = inside, any size), in working pixels of `work_size`: the region's centre and
// width on its top and bottom rows, extended linearly to the wedge's apex (zero width) and to the
// bottom row, the width divided by options.width. A region that does not widen downwards (a
// blob) gets its top row's centre as the apex. Returns false for an empty region.
bool FitWedgeToRegion(const cv::Mat& region, cv::Size work_size, const RegionOptions& options,
                      Wedge* wedge);

// Geometry of a 0/255 mask, as TrailEstimate reports it: centroid, bounding box, area, and the
// principal axis from image-up (−v) towards +u in (−π/2, π/2]. Empty mask: area 0.
struct RegionGeometry {
  double area_px = 0;
  cv::Point2d centroid;
  cv::Rect2d bbox;
  double direction_rad = 0;
};
RegionGeometry MeasureRegion(const cv::Mat& mask);

}  // namespace trailscope::trail_wedge
