#include "trailscope/eval/plot_canvas.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace trailscope::eval {
namespace {

TEST(PlotCanvasTest, NiceTicks) {
  EXPECT_EQ(NiceTicks(0, 1, 6), (std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1}));
  const auto t = NiceTicks(0, 97, 6);
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t.front(), 0);
  EXPECT_EQ(t[1], 20);
  EXPECT_EQ(t.back(), 80);
  const auto n = NiceTicks(-3.2, 4.9, 5);
  EXPECT_EQ(n.front(), -2);
  EXPECT_EQ(n[1] - n[0], 2);
  EXPECT_EQ(NiceTicks(2, 2).size(), 1u);
  EXPECT_THROW(NiceTicks(1, 0), std::invalid_argument);
}

TEST(PlotCanvasTest, TickLabels) {
  EXPECT_EQ(TickLabel(200, 50), "200");
  EXPECT_EQ(TickLabel(0.4, 0.2), "0.4");
  EXPECT_EQ(TickLabel(0.75, 0.25), "0.75");
  EXPECT_EQ(TickLabel(0.6000000000000001, 0.2), "0.6");
  EXPECT_EQ(TickLabel(-0.0, 0.5), "0.0");
}

TEST(PlotCanvasTest, MapsDataToTheAreaWithYUp) {
  PlotStyle style;  // 960×540, margins 90/30/50/80
  PlotCanvas c(style, 0, 10, 0, 1);
  EXPECT_EQ(c.area(), cv::Rect(90, 50, 840, 410));
  EXPECT_EQ(c.ToPixel(0, 0), cv::Point(90, 460));
  EXPECT_EQ(c.ToPixel(10, 1), cv::Point(930, 50));
  EXPECT_EQ(c.image().size(), cv::Size(960, 540));
  EXPECT_THROW(PlotCanvas(style, 0, 0, 0, 1), std::invalid_argument);
  style.size = cv::Size(100, 100);
  EXPECT_FALSE(style.IsValid(nullptr));
}

}  // namespace
}  // namespace trailscope::eval
