#include "trailscope/trail_wedge/wedge.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace trailscope::trail_wedge {

double Wedge::LeftAt(double v, int height) const {
  const double span = height - apex_v;
  const double t = span > 0 ? (v - apex_v) / span : 1.0;
  return apex_u + t * (bottom_left - apex_u);
}

double Wedge::RightAt(double v, int height) const {
  const double span = height - apex_v;
  const double t = span > 0 ? (v - apex_v) / span : 1.0;
  return apex_u + t * (bottom_right - apex_u);
}

Wedge Wedge::Scaled(double sx, double sy) const {
  // Pixel centres: x_new + 0.5 = sx (x + 0.5).
  auto su = [sx](double u) { return sx * (u + 0.5) - 0.5; };
  Wedge w;
  w.apex_u = su(apex_u), w.apex_v = sy * (apex_v + 0.5) - 0.5;
  w.bottom_left = su(bottom_left), w.bottom_right = su(bottom_right);
  return w;
}

bool RegionOptions::IsValid(std::string* why) const {
  if (width <= 0 || width > 1) {
    if (why) *why = "region width must be in (0, 1]";
    return false;
  }
  if (top < 0 || top >= 1) {
    if (why) *why = "region top must be in [0, 1)";
    return false;
  }
  return true;
}

cv::Mat RasteriseRegion(const Wedge& wedge, cv::Size work_size, const RegionOptions& options,
                        cv::Size size) {
  cv::Mat mask = cv::Mat::zeros(size, CV_8U);
  const Wedge w = wedge.Scaled(static_cast<double>(size.width) / work_size.width,
                               static_cast<double>(size.height) / work_size.height);
  const int h = size.height;
  const double top = w.apex_v + options.top * (h - w.apex_v);
  const double keep = options.width;
  auto edges = [&](double v, double* l, double* r) {
    const double left = w.LeftAt(v, h), right = w.RightAt(v, h), c = 0.5 * (left + right);
    *l = c - 0.5 * keep * (right - left), *r = c + 0.5 * keep * (right - left);
  };
  double tl, tr, bl, br;
  edges(top, &tl, &tr);
  edges(h, &bl, &br);
  // fillConvexPoly with sub-pixel corners (4 fractional bits) keeps the edges where they are.
  constexpr int kShift = 4;
  constexpr double kScale = 1 << kShift;
  auto p = [](double u, double v) {
    return cv::Point(static_cast<int>(std::lround(u * kScale)),
                     static_cast<int>(std::lround(v * kScale)));
  };
  const cv::Point corners[4] = {p(tl, top), p(tr, top), p(br, h - 0.5), p(bl, h - 0.5)};
  cv::fillConvexPoly(mask, corners, 4, cv::Scalar(255), cv::LINE_8, kShift);
  return mask;
}

bool FitWedgeToRegion(const cv::Mat& region, cv::Size work_size, const RegionOptions& options,
                      Wedge* wedge) {
  if (region.empty() || region.type() != CV_8UC1) return false;
  // Per row: the centre and width of the region's run of columns l..r (pixel centres; the run is
  // r − l + 1 pixels wide). Rows whose run touches the image border are cut by it and are left
  // out of the fit while any other row is left.
  struct Row {
    double v, centre, width;
    bool cut;
  };
  std::vector<Row> rows;
  for (int v = 0; v < region.rows; ++v) {
    const uint8_t* row = region.ptr<uint8_t>(v);
    int l = -1, r = -1;
    for (int u = 0; u < region.cols; ++u)
      if (row[u]) r = u, l = l < 0 ? u : l;
    if (l >= 0)
      rows.push_back({double(v), 0.5 * (l + r), r - l + 1.0, l == 0 || r == region.cols - 1});
  }
  if (rows.empty()) return false;
  const bool any_whole = std::any_of(rows.begin(), rows.end(), [](const Row& r) { return !r.cut; });
  // Least squares of centre and width against the row: x = a + b·v.
  double n = 0, sv = 0, svv = 0, sc = 0, svc = 0, sw = 0, svw = 0;
  for (const Row& r : rows) {
    if (any_whole && r.cut) continue;
    n += 1, sv += r.v, svv += r.v * r.v, sc += r.centre, svc += r.v * r.centre;
    sw += r.width, svw += r.v * r.width;
  }
  const double det = n * svv - sv * sv;
  const double h = region.rows;
  Wedge w;
  const double width_slope = det > 1e-9 ? (n * svw - sv * sw) / det : 0.0;
  if (width_slope > 0) {
    const double width0 = (sw - width_slope * sv) / n;
    const double centre_slope = (n * svc - sv * sc) / det, centre0 = (sc - centre_slope * sv) / n;
    // The wedge is the region's width / options.width wide, falling linearly to 0 at the apex.
    w.apex_v = -width0 / width_slope;
    w.apex_u = centre0 + centre_slope * w.apex_v;
    const double centre = centre0 + centre_slope * h,
                 width = (width0 + width_slope * h) / options.width;
    w.bottom_left = centre - 0.5 * width, w.bottom_right = centre + 0.5 * width;
  } else {
    // A region that does not widen downwards (a blob): the apex at its top row's centre, the
    // bottom edge its lowest row's run widened as the region option says.
    const Row& top = rows.front();
    const Row& bottom = rows.back();
    w.apex_u = top.centre, w.apex_v = top.v;
    const double t = (h - top.v) / std::max(1.0, bottom.v - top.v);
    const double centre = top.centre + t * (bottom.centre - top.centre);
    const double width = t * bottom.width / options.width;
    w.bottom_left = centre - 0.5 * width, w.bottom_right = centre + 0.5 * width;
  }
  *wedge = w.Scaled(static_cast<double>(work_size.width) / region.cols,
                    static_cast<double>(work_size.height) / region.rows);
  return true;
}

RegionGeometry MeasureRegion(const cv::Mat& mask) {
  RegionGeometry g;
  const cv::Moments m = cv::moments(mask, true);
  if (m.m00 <= 0) return g;
  g.area_px = m.m00;
  g.centroid = {m.m10 / m.m00, m.m01 / m.m00};
  const cv::Rect box = cv::boundingRect(mask);
  g.bbox = cv::Rect2d(box.x, box.y, box.width, box.height);
  // Principal axis of the second central moments; angle from −v towards +u.
  const double mu20 = m.mu20 / m.m00, mu02 = m.mu02 / m.m00, mu11 = m.mu11 / m.m00;
  const double theta = 0.5 * std::atan2(2 * mu11, mu20 - mu02);  // from +u towards +v
  double dir = theta + M_PI / 2;                                 // from −v towards +u
  while (dir > M_PI / 2) dir -= M_PI;
  while (dir <= -M_PI / 2) dir += M_PI;
  g.direction_rad = dir;
  return g;
}

}  // namespace trailscope::trail_wedge
