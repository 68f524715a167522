#include "trailscope/eval/trajectory_plot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace trailscope::eval {

cv::Mat RenderTrajectoryPlot(const std::vector<TrajectorySeries>& series,
                             const TrajectoryPlotOptions& options) {
  const int h = options.horizontal_axis, v = options.vertical_axis;
  if (h < 0 || h > 2 || v < 0 || v > 2 || h == v) {
    throw std::invalid_argument("RenderTrajectoryPlot: axes must be two different of 0, 1, 2");
  }
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    for (const auto& p : s.positions) {
      if (!p.allFinite()) continue;
      x0 = std::min(x0, p(h));
      x1 = std::max(x1, p(h));
      y0 = std::min(y0, p(v));
      y1 = std::max(y1, p(v));
    }
  }
  if (!(x1 >= x0)) throw std::invalid_argument("RenderTrajectoryPlot: no finite position");
  // Equal scale: widen the narrower extent to the plot area's aspect ratio.
  const PlotStyle& st = options.style;
  const double area_w = st.size.width - st.margin_left - st.margin_right;
  const double area_h = st.size.height - st.margin_top - st.margin_bottom;
  double w = std::max(x1 - x0, 1e-6), ht = std::max(y1 - y0, 1e-6);
  w *= 1 + 2 * options.padding;
  ht *= 1 + 2 * options.padding;
  if (w / ht > area_w / area_h)
    ht = w * area_h / area_w;
  else
    w = ht * area_w / area_h;
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  PlotCanvas canvas(st, cx - w / 2, cx + w / 2, cy - ht / 2, cy + ht / 2);
  const char* names = "xyz";
  canvas.XAxis(std::string(1, names[h]) + " [" + options.unit + "]");
  canvas.YAxis(std::string(1, names[v]) + " [" + options.unit + "]");

  std::vector<std::string> labels;
  std::vector<cv::Scalar> colors;
  for (size_t i = 0; i < series.size(); ++i) {
    const TrajectorySeries& s = series[i];
    const cv::Scalar color = s.color[0] < 0 ? PaletteColor(static_cast<int>(i)) : s.color;
    std::vector<cv::Point> points;
    for (const auto& p : s.positions) {
      if (p.allFinite()) points.push_back(canvas.ToPixel(p(h), p(v)));
    }
    if (points.size() >= 2) {
      cv::polylines(canvas.image(), points, false, color, 2, cv::LINE_AA);
    }
    if (!points.empty()) cv::circle(canvas.image(), points.front(), 6, color, 2, cv::LINE_AA);
    labels.push_back(s.label);
    colors.push_back(color);
  }
  canvas.Frame();
  canvas.Legend(labels, colors, true);
  canvas.Title(options.title);
  return canvas.image();
}

}  // namespace trailscope::eval
