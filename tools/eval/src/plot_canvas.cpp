#include "trailscope/eval/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "trailscope/records/number_format.h"

namespace trailscope::eval {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrid(225, 225, 225);
constexpr double kLabelScale = 1.1;
constexpr double kTitleScale = 1.3;

// Heckbert's nice number: 1, 2, 5 or 10 × 10^k near x (rounded or not smaller).
double NiceNumber(double x, bool round) {
  const double exponent = std::floor(std::log10(x));
  const double fraction = x / std::pow(10.0, exponent);
  double nice;
  if (round)
    nice = fraction < 1.5 ? 1 : fraction < 3 ? 2 : fraction < 7 ? 5 : 10;
  else
    nice = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10;
  return nice * std::pow(10.0, exponent);
}

int Thickness(double scale) { return scale >= 0.6 ? 2 : 1; }

}  // namespace

bool PlotStyle::IsValid(std::string* error) const {
  if (size.width < margin_left + margin_right + 50 ||
      size.height < margin_top + margin_bottom + 50) {
    if (error) *error = "image too small for the margins";
    return false;
  }
  if (!(font_scale > 0.1 && font_scale < 5)) {
    if (error) *error = "font_scale must be in (0.1, 5)";
    return false;
  }
  return true;
}

cv::Scalar PaletteColor(int index) {
  // Tableau 10, as BGR.
  static const cv::Scalar kColors[] = {
      {180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};
  return kColors[((index % 10) + 10) % 10];
}

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || hi < lo) {
    throw std::invalid_argument("NiceTicks: need finite lo <= hi");
  }
  if (lo == hi) return {lo};
  target_count = std::max(target_count, 2);
  const double range = NiceNumber(hi - lo, false);
  const double spacing = NiceNumber(range / (target_count - 1), true);
  std::vector<double> ticks;
  const double first = std::ceil(lo / spacing - 1e-9) * spacing;
  for (double t = first; t <= hi + 1e-9 * spacing; t += spacing) {
    ticks.push_back(std::fabs(t) < 1e-12 * spacing ? 0.0 : t);
  }
  return ticks;
}

std::string TickLabel(double value, double spacing) {
  int decimals = 0;
  if (spacing > 0 && spacing < 1) {
    decimals = static_cast<int>(std::ceil(-std::log10(spacing) - 1e-9));
    // 0.25 needs two decimals although log10 says one.
    while (decimals < 10 && std::fabs(std::round(spacing * std::pow(10, decimals)) -
                                      spacing * std::pow(10, decimals)) > 1e-6) {
      ++decimals;
    }
  }
  return records::FormatFixed(value, decimals);
}

PlotCanvas::PlotCanvas(const PlotStyle& style, double x_min, double x_max, double y_min,
                       double y_max)
    : style_(style), x_min_(x_min), x_max_(x_max), y_min_(y_min), y_max_(y_max) {
  std::string error;
  if (!style.IsValid(&error)) throw std::invalid_argument("PlotStyle: " + error);
  if (!(x_max > x_min) || !(y_max > y_min) || !std::isfinite(x_max - x_min) ||
      !std::isfinite(y_max - y_min)) {
    throw std::invalid_argument("PlotCanvas: empty or non-finite data range");
  }
  image_ = cv::Mat(style.size, CV_8UC3, cv::Scalar(255, 255, 255));
  area_ = cv::Rect(style.margin_left, style.margin_top,
                   style.size.width - style.margin_left - style.margin_right,
                   style.size.height - style.margin_top - style.margin_bottom);
}

cv::Point PlotCanvas::ToPixel(double x, double y) const {
  const double u = area_.x + (x - x_min_) / (x_max_ - x_min_) * area_.width;
  const double v = area_.y + area_.height - (y - y_min_) / (y_max_ - y_min_) * area_.height;
  return cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
}

void PlotCanvas::Text(const std::string& text, cv::Point anchor, TextAlign align, double scale,
                      const cv::Scalar& color) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, Thickness(scale), &baseline);
  int x = anchor.x;
  if (align == TextAlign::kCenter) x -= size.width / 2;
  if (align == TextAlign::kRight) x -= size.width;
  // anchor.y is the vertical centre of the text.
  cv::putText(image_, text, cv::Point(x, anchor.y + size.height / 2), kFont, scale, color,
              Thickness(scale), cv::LINE_AA);
}

void PlotCanvas::VerticalText(const std::string& text, cv::Point centre, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, Thickness(scale), &baseline);
  cv::Mat horizontal(size.height + baseline + 4, size.width + 4, CV_8UC3,
                     cv::Scalar(255, 255, 255));
  cv::putText(horizontal, text, cv::Point(2, size.height + 2), kFont, scale, kBlack,
              Thickness(scale), cv::LINE_AA);
  cv::Mat vertical;
  cv::rotate(horizontal, vertical, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect target(centre.x - vertical.cols / 2, centre.y - vertical.rows / 2, vertical.cols,
                  vertical.rows);
  target &= cv::Rect(0, 0, image_.cols, image_.rows);
  vertical(cv::Rect(0, 0, target.width, target.height)).copyTo(image_(target));
}

void PlotCanvas::Title(const std::string& text) {
  Text(text, cv::Point(area_.x + area_.width / 2, style_.margin_top / 2), TextAlign::kCenter,
       style_.font_scale * kTitleScale);
}

void PlotCanvas::XAxis(const std::string& label, int target_ticks) {
  const std::vector<double> ticks = NiceTicks(x_min_, x_max_, target_ticks);
  const double spacing = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const cv::Point p = ToPixel(t, y_min_);
    cv::line(image_, cv::Point(p.x, area_.y), cv::Point(p.x, area_.y + area_.height), kGrid, 1);
    cv::line(image_, p, p + cv::Point(0, 5), kBlack, 1);
    Text(TickLabel(t, spacing), p + cv::Point(0, 16), TextAlign::kCenter, style_.font_scale);
  }
  Text(label, cv::Point(area_.x + area_.width / 2, area_.y + area_.height + 50), TextAlign::kCenter,
       style_.font_scale * kLabelScale);
}

void PlotCanvas::YAxis(const std::string& label, int target_ticks) {
  const std::vector<double> ticks = NiceTicks(y_min_, y_max_, target_ticks);
  const double spacing = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const cv::Point p = ToPixel(x_min_, t);
    cv::line(image_, cv::Point(area_.x, p.y), cv::Point(area_.x + area_.width, p.y), kGrid, 1);
    cv::line(image_, p, p - cv::Point(5, 0), kBlack, 1);
    Text(TickLabel(t, spacing), p - cv::Point(8, 0), TextAlign::kRight, style_.font_scale);
  }
  VerticalText(label, cv::Point(18, area_.y + area_.height / 2), style_.font_scale * kLabelScale);
}

void PlotCanvas::XCategories(const std::vector<std::string>& labels, const std::vector<double>& x) {
  for (size_t i = 0; i < labels.size() && i < x.size(); ++i) {
    const cv::Point p = ToPixel(x[i], y_min_);
    Text(labels[i], p + cv::Point(0, 18), TextAlign::kCenter, style_.font_scale * kLabelScale);
  }
}

void PlotCanvas::YCategories(const std::vector<std::string>& labels, const std::vector<double>& y) {
  for (size_t i = 0; i < labels.size() && i < y.size(); ++i) {
    const cv::Point p = ToPixel(x_min_, y[i]);
    Text(labels[i], p - cv::Point(8, 0), TextAlign::kRight, style_.font_scale * kLabelScale);
  }
}

void PlotCanvas::Frame() { cv::rectangle(image_, area_, kBlack, 1); }

int PlotCanvas::TextWidth(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, Thickness(scale), &baseline).width;
}

void PlotCanvas::Legend(const std::vector<std::string>& labels,
                        const std::vector<cv::Scalar>& colors, bool lines, bool above_area) {
  if (labels.empty()) return;
  const double scale = style_.font_scale;
  const int row = static_cast<int>(std::lround(32 * scale + 6));
  const int swatch = 28, gap = 16;
  auto color_of = [&](size_t i) {
    return i < colors.size() ? colors[i] : PaletteColor(static_cast<int>(i));
  };
  auto draw_entry = [&](size_t i, int x, int cy) {
    if (lines) {
      cv::line(image_, cv::Point(x, cy), cv::Point(x + swatch - 6, cy), color_of(i), 2,
               cv::LINE_AA);
    } else {
      cv::rectangle(image_, cv::Rect(x, cy - 6, swatch - 10, 12), color_of(i), cv::FILLED);
    }
    Text(labels[i], cv::Point(x + swatch, cy), TextAlign::kLeft, scale);
  };
  if (above_area) {
    int total = 0;
    for (const auto& l : labels) total += swatch + TextWidth(l, scale) + gap;
    int x = area_.x + area_.width - total + gap;
    const int cy = area_.y - row / 2 - 2;
    for (size_t i = 0; i < labels.size(); ++i) {
      draw_entry(i, x, cy);
      x += swatch + TextWidth(labels[i], scale) + gap;
    }
    return;
  }
  int width = 0;
  for (const auto& l : labels) width = std::max(width, TextWidth(l, scale));
  const cv::Rect box(area_.x + area_.width - width - swatch - 26, area_.y + 8, width + swatch + 18,
                     row * static_cast<int>(labels.size()) + 8);
  cv::rectangle(image_, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(image_, box, cv::Scalar(160, 160, 160), 1);
  for (size_t i = 0; i < labels.size(); ++i) {
    draw_entry(i, box.x + 6, box.y + 4 + row * static_cast<int>(i) + row / 2);
  }
}

void WritePng(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace trailscope::eval
