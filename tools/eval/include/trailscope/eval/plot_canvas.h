// Shared drawing pieces of the report's PNG plots (OpenCV only): a white canvas with a plot area
// mapping data to pixels, "nice" axis ticks, axis labels (the y label drawn vertically), a title,
// a legend and a colour palette. Used by bar_chart.h, trajectory_plot.h and timing_plot.h.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace trailscope::eval {

struct PlotStyle {
  cv::Size size{960, 540};  // output image size (px)
  double font_scale = 0.5;  // Hershey-simplex scale of tick labels; labels ×1.1, title ×1.3
  int margin_left = 90;     // room for the y tick labels and the y label
  int margin_right = 30;
  int margin_top = 50;     // room for the title
  int margin_bottom = 80;  // room for the x tick labels and the x label

  bool IsValid(std::string* error) const;
};

// Tableau-10 colours (BGR), cycling.
cv::Scalar PaletteColor(int index);

// Ticks at 1, 2 or 5 × 10^k spacing covering [lo, hi] with about `target_count` ticks
// (P. Heckbert, "Nice numbers for graph labels", Graphics Gems, 1990). Returns the tick values
// inside [lo, hi]; lo == hi gives that single value.
std::vector<double> NiceTicks(double lo, double hi, int target_count = 6);

// A tick label: as few decimals as the tick spacing needs (0.25 → "0.25", 200 → "200").
std::string TickLabel(double value, double spacing);

enum class TextAlign { kLeft, kCenter, kRight };

class PlotCanvas {
 public:
  // A white image of style.size whose plot area is the image minus the margins, mapping
  // [x_min, x_max] × [y_min, y_max] (y up). Throws std::invalid_argument for an empty range.
  PlotCanvas(const PlotStyle& style, double x_min, double x_max, double y_min, double y_max);

  cv::Mat& image() { return image_; }
  const cv::Rect& area() const { return area_; }
  cv::Point ToPixel(double x, double y) const;

  void Title(const std::string& text);
  // Numeric ticks with grid lines and a label on each axis.
  void XAxis(const std::string& label, int target_ticks = 8);
  void YAxis(const std::string& label, int target_ticks = 6);
  // Category labels centred at the given x positions, below the area (for bar charts).
  void XCategories(const std::vector<std::string>& labels, const std::vector<double>& x);
  // Category labels at the given y positions, left of the area (for horizontal bars).
  void YCategories(const std::vector<std::string>& labels, const std::vector<double>& y);
  void Frame();  // the plot area's border
  // A legend: a colour swatch (or a line when `lines` is true) and a label per entry, in a box
  // in the top-right corner of the area, or (above_area) in one row right-aligned in the top
  // margin, where it cannot hide data.
  void Legend(const std::vector<std::string>& labels, const std::vector<cv::Scalar>& colors,
              bool lines = false, bool above_area = false);
  // Width in pixels of a text at a scale (to make room for labels).
  static int TextWidth(const std::string& text, double scale);

  void Text(const std::string& text, cv::Point anchor, TextAlign align, double scale,
            const cv::Scalar& color = cv::Scalar(0, 0, 0));
  void VerticalText(const std::string& text, cv::Point centre, double scale);

 private:
  PlotStyle style_;
  cv::Mat image_;
  cv::Rect area_;
  double x_min_, x_max_, y_min_, y_max_;
};

// Writes a PNG; throws std::runtime_error naming the file on failure.
void WritePng(const std::string& path, const cv::Mat& image);

}  // namespace trailscope::eval
