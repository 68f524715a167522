#include "trailscope/eval/bar_chart.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "trailscope/records/number_format.h"

namespace trailscope::eval {
namespace {

void CheckShape(const std::vector<std::vector<double>>& m, size_t series, size_t groups,
                const char* what) {
  if (m.size() != series) {
    throw std::invalid_argument(std::string("RenderBarChart: ") + what + " needs one row a series");
  }
  for (const auto& row : m) {
    if (row.size() != groups) {
      throw std::invalid_argument(std::string("RenderBarChart: ") + what +
                                  " needs one value a group");
    }
  }
}

}  // namespace

cv::Mat RenderBarChart(const BarChartData& data, const BarChartOptions& options) {
  const size_t n_series = data.series.size(), n_groups = data.groups.size();
  if (n_series == 0 || n_groups == 0) {
    throw std::invalid_argument("RenderBarChart: need at least one series and one group");
  }
  CheckShape(data.values, n_series, n_groups, "values");
  const bool has_errors = !data.errors.empty();
  if (has_errors) CheckShape(data.errors, n_series, n_groups, "errors");
  if (!data.colors.empty() && data.colors.size() != n_series)
    throw std::invalid_argument("RenderBarChart: colors needs one entry a series (or none)");
  if (!(options.group_width > 0 && options.group_width <= 1)) {
    throw std::invalid_argument("RenderBarChart: group_width must be in (0, 1]");
  }
  auto error_of = [&](size_t s, size_t g) {
    const double e = has_errors ? data.errors[s][g] : 0.0;
    return std::isfinite(e) ? std::fabs(e) : 0.0;
  };

  double y_max = options.y_max;
  if (!std::isfinite(y_max)) {
    y_max = options.y_min;
    for (size_t s = 0; s < n_series; ++s)
      for (size_t g = 0; g < n_groups; ++g)
        if (std::isfinite(data.values[s][g]))
          y_max = std::max(y_max, data.values[s][g] + error_of(s, g));
    y_max =
        y_max > options.y_min ? options.y_min + 1.1 * (y_max - options.y_min) : options.y_min + 1.0;
  }
  // Group g occupies x ∈ [g, g + 1); its bars fill the middle group_width of it.
  PlotCanvas canvas(options.style, 0.0, static_cast<double>(n_groups), options.y_min, y_max);
  canvas.YAxis(data.y_label);
  const double bar_width = options.group_width / n_series;
  std::vector<double> centres;
  std::vector<cv::Scalar> colors;
  for (size_t s = 0; s < n_series; ++s)
    colors.push_back(data.colors.empty() ? PaletteColor(static_cast<int>(s)) : data.colors[s]);
  for (size_t g = 0; g < n_groups; ++g) {
    centres.push_back(g + 0.5);
    for (size_t s = 0; s < n_series; ++s) {
      const double left = g + 0.5 - options.group_width / 2 + s * bar_width;
      const double value = data.values[s][g];
      const double mid = left + bar_width / 2;
      if (!std::isfinite(value)) {
        canvas.Text("n/a", canvas.ToPixel(mid, options.y_min) - cv::Point(0, 10),
                    TextAlign::kCenter, options.style.font_scale * 0.8, cv::Scalar(120, 120, 120));
        continue;
      }
      const double top = std::clamp(value, options.y_min, y_max);
      const cv::Point p0 = canvas.ToPixel(left + 0.05 * bar_width, options.y_min);
      const cv::Point p1 = canvas.ToPixel(left + 0.95 * bar_width, top);
      cv::rectangle(canvas.image(), cv::Rect(p0, p1), colors[s], cv::FILLED);
      const double err = error_of(s, g);
      int label_y = p1.y;
      if (err > 0) {
        const cv::Point lo = canvas.ToPixel(mid, std::max(value - err, options.y_min));
        const cv::Point hi = canvas.ToPixel(mid, std::min(value + err, y_max));
        const int cap = std::max(3, (p1.x - p0.x) / 4);
        cv::line(canvas.image(), lo, hi, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        cv::line(canvas.image(), lo - cv::Point(cap, 0), lo + cv::Point(cap, 0),
                 cv::Scalar(0, 0, 0), 1);
        cv::line(canvas.image(), hi - cv::Point(cap, 0), hi + cv::Point(cap, 0),
                 cv::Scalar(0, 0, 0), 1);
        label_y = std::min(label_y, hi.y);
      }
      if (options.value_decimals >= 0) {
        canvas.Text(records::FormatFixed(value, options.value_decimals),
                    cv::Point((p0.x + p1.x) / 2, label_y - 10), TextAlign::kCenter,
                    options.style.font_scale * 0.8);
      }
    }
  }
  canvas.XCategories(data.groups, centres);
  canvas.Frame();
  canvas.Legend(data.series, colors);
  canvas.Title(data.title);
  return canvas.image();
}

}  // namespace trailscope::eval
