#include "trailscope/eval/trajectory_plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "plots_test_util.h"

namespace trailscope::eval {
namespace {

std::vector<TrajectorySeries> Loop() {
  TrajectorySeries gt{"ground truth", {}, cv::Scalar(60, 60, 60)}, est{"depth_lsd (Sim(3))", {}};
  for (int i = 0; i <= 100; ++i) {
    const double a = 2 * M_PI * i / 100;
    gt.positions.emplace_back(5 * std::cos(a), 0.0, 3 * std::sin(a) + 3);
    est.positions.emplace_back(5.2 * std::cos(a) + 0.1, 0.05, 3 * std::sin(a) + 3.2);
  }
  return {gt, est};
}

TEST(TrajectoryPlotTest, WritesAPngOfTheRequestedSize) {
  const cv::Mat image = RenderTrajectoryPlot(Loop());
  testing::TempPng png("trajectory");
  WritePng(png.path(), image);
  ASSERT_TRUE(std::filesystem::exists(png.path()));
  EXPECT_EQ(cv::imread(png.path()).size(), cv::Size(800, 720));
  if (const char* dir = std::getenv("TRAILSCOPE_EVAL_PLOT_DIR")) {
    WritePng(std::string(dir) + "/trajectory.png", image);
  }
}

TEST(TrajectoryPlotTest, DrawsTheSeriesColoursAndChecksInput) {
  const cv::Mat image = RenderTrajectoryPlot(Loop());
  const cv::Scalar est_color = PaletteColor(1);
  int est_pixels = 0;
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      const cv::Vec3b p = image.at<cv::Vec3b>(v, u);
      est_pixels += p[0] == est_color[0] && p[1] == est_color[1] && p[2] == est_color[2];
    }
  EXPECT_GT(est_pixels, 500);  // a loop of ~30 px radius at least, 2 px wide
  EXPECT_THROW(RenderTrajectoryPlot({}), std::invalid_argument);
  TrajectoryPlotOptions o;
  o.vertical_axis = 0;
  EXPECT_THROW(RenderTrajectoryPlot(Loop(), o), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::eval
