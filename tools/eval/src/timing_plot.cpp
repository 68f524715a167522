#include "trailscope/eval/timing_plot.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "trailscope/records/number_format.h"

namespace trailscope::eval {
namespace {

std::string Label(const NodeTimingBar& n) {
  std::string text = records::FormatFixed(n.mean_ms, 2) + " ms";
  if (std::isfinite(n.p95_ms)) text += " (p95 " + records::FormatFixed(n.p95_ms, 2) + ")";
  return text;
}

}  // namespace

cv::Mat RenderTimingPlot(const std::vector<NodeTimingBar>& nodes,
                         const TimingPlotOptions& options) {
  if (nodes.empty()) throw std::invalid_argument("RenderTimingPlot: no node");
  // The x range must leave room, right of each whisker, for its value label.
  const double label_scale = options.style.font_scale * 0.85;
  const double area_w =
      options.style.size.width - options.style.margin_left - options.style.margin_right;
  double x_max = 0.0;
  for (const auto& n : nodes) {
    const double end = std::max(std::isfinite(n.mean_ms) ? n.mean_ms : 0.0,
                                std::isfinite(n.p95_ms) ? n.p95_ms : 0.0);
    const double label_px = PlotCanvas::TextWidth(Label(n), label_scale) + 12.0;
    if (label_px < 0.8 * area_w) x_max = std::max(x_max, end * area_w / (area_w - label_px));
  }
  if (!(x_max > 0)) x_max = 1.0;
  const double count = static_cast<double>(nodes.size());
  // Node i (from the top) is centred at y = count − i − 0.5.
  PlotCanvas canvas(options.style, 0.0, x_max, 0.0, count);
  canvas.XAxis("time per call [ms]");
  const cv::Scalar mean_color = PaletteColor(0), p95_color(0, 0, 0);
  std::vector<std::string> labels;
  std::vector<double> centres;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const NodeTimingBar& n = nodes[i];
    const double y = count - static_cast<double>(i) - 0.5;
    labels.push_back(n.node);
    centres.push_back(y);
    if (!std::isfinite(n.mean_ms)) continue;
    const cv::Point p0 = canvas.ToPixel(0.0, y - 0.3), p1 = canvas.ToPixel(n.mean_ms, y + 0.3);
    cv::rectangle(canvas.image(), cv::Rect(p0, p1), mean_color, cv::FILLED);
    int label_x = p1.x;
    if (std::isfinite(n.p95_ms)) {
      const cv::Point a = canvas.ToPixel(n.mean_ms, y), b = canvas.ToPixel(n.p95_ms, y);
      const cv::Point cap(0, std::max(3, (p0.y - p1.y) / 3));
      cv::line(canvas.image(), a, b, p95_color, 1, cv::LINE_AA);
      cv::line(canvas.image(), b - cap, b + cap, p95_color, 2);
      label_x = std::max(label_x, b.x);
    }
    canvas.Text(Label(n), cv::Point(label_x + 6, canvas.ToPixel(0, y).y), TextAlign::kLeft,
                label_scale);
  }
  canvas.YCategories(labels, centres);
  canvas.Frame();
  canvas.Legend({"mean", "p95"}, {mean_color, p95_color}, false, true);
  canvas.Title(options.title);
  return canvas.image();
}

}  // namespace trailscope::eval
