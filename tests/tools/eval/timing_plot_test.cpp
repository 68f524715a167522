#include "trailscope/eval/timing_plot.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "plots_test_util.h"

namespace trailscope::eval {
namespace {

TEST(TimingPlotTest, WritesAPngOfTheRequestedSize) {
  const std::vector<NodeTimingBar> nodes = {{"source", 1.2, 2.0},
                                            {"depth_lsd", 31.5, 55.0},
                                            {"ground_ransac", 12.25, 20.5},
                                            {"detector", 4.5, 7.75},
                                            {"validator", 0.4, std::nan("")}};
  TimingPlotOptions o;
  o.style.size = cv::Size(900, 400);
  const cv::Mat image = RenderTimingPlot(nodes, o);
  testing::TempPng png("timing");
  WritePng(png.path(), image);
  ASSERT_TRUE(std::filesystem::exists(png.path()));
  EXPECT_EQ(cv::imread(png.path()).size(), cv::Size(900, 400));
  if (const char* dir = std::getenv("TRAILSCOPE_EVAL_PLOT_DIR")) {
    WritePng(std::string(dir) + "/timing.png", image);
  }
  EXPECT_THROW(RenderTimingPlot({}), std::invalid_argument);
  EXPECT_THROW(WritePng("/nonexistent/dir/x.png", image), std::runtime_error);
}

}  // namespace
}  // namespace trailscope::eval
