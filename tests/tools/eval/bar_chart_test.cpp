#include "trailscope/eval/bar_chart.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "plots_test_util.h"

namespace trailscope::eval {
namespace {

BarChartData TrailSuccess() {
  BarChartData d;
  d.title = "Trail success per sequence";
  d.y_label = "hit rate";
  d.groups = {"forest_a", "forest_b", "photos"};
  d.series = {"original", "3-D aided (lsd)", "baseline"};
  d.values = {{0.55, 0.40, 0.62}, {0.80, 0.71, std::nan("")}, {0.30, 0.35, 0.28}};
  d.errors = {{0.05, 0.08, 0.0}, {0.04, 0.06, 0.0}, {0.0, 0.0, 0.0}};
  return d;
}

bool Near(const cv::Vec3b& pixel, const cv::Scalar& color) {
  return std::abs(pixel[0] - color[0]) < 3 && std::abs(pixel[1] - color[1]) < 3 &&
         std::abs(pixel[2] - color[2]) < 3;
}

TEST(BarChartTest, WritesAPngOfTheRequestedSize) {
  BarChartOptions o;
  o.y_max = 1.0;
  const cv::Mat image = RenderBarChart(TrailSuccess(), o);
  testing::TempPng png("bar_chart");
  WritePng(png.path(), image);
  ASSERT_TRUE(std::filesystem::exists(png.path()));
  const cv::Mat back = cv::imread(png.path());
  EXPECT_EQ(back.size(), cv::Size(960, 540));
  if (const char* dir = std::getenv("TRAILSCOPE_EVAL_PLOT_DIR")) {
    WritePng(std::string(dir) + "/bar_chart.png", image);  // for looking at it
  }
}

TEST(BarChartTest, BarsHaveTheirValueHeightAndSeriesColour) {
  BarChartOptions o;
  o.y_max = 1.0;
  o.value_decimals = -1;
  const cv::Mat image = RenderBarChart(TrailSuccess(), o);
  PlotCanvas reference(o.style, 0, 3, 0, 1);  // same mapping as the chart
  // Group 0, series 1 (0.80): bar x centre = 0.5 − 0.4 + 1.5·(0.8/3).
  const double x = 0.5 - 0.4 + 1.5 * 0.8 / 3;
  EXPECT_TRUE(Near(image.at<cv::Vec3b>(reference.ToPixel(x, 0.70)), PaletteColor(1)));
  EXPECT_TRUE(Near(image.at<cv::Vec3b>(reference.ToPixel(x - 0.05, 0.10)), PaletteColor(1)));
  const cv::Vec3b above = image.at<cv::Vec3b>(reference.ToPixel(x - 0.05, 0.90));
  EXPECT_FALSE(Near(above, PaletteColor(1)));  // the bar stops at 0.80
  // Group 2, series 1 is NaN: no bar there.
  const double x_nan = 2.5 - 0.4 + 1.5 * 0.8 / 3;
  EXPECT_FALSE(Near(image.at<cv::Vec3b>(reference.ToPixel(x_nan, 0.3)), PaletteColor(1)));
}

TEST(BarChartTest, RejectsMismatchedShapes) {
  BarChartData d = TrailSuccess();
  d.values.pop_back();
  EXPECT_THROW(RenderBarChart(d), std::invalid_argument);
  d = TrailSuccess();
  d.errors[0].pop_back();
  EXPECT_THROW(RenderBarChart(d), std::invalid_argument);
  d = TrailSuccess();
  d.errors.clear();  // no error bars is fine
  EXPECT_EQ(RenderBarChart(d).size(), cv::Size(960, 540));
}

}  // namespace
}  // namespace trailscope::eval
