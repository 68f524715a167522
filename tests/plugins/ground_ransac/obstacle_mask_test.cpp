#include "trailscope/ground_ransac/obstacle_mask.h"

#include <gtest/gtest.h>

namespace trailscope::ground {
namespace {

const PinholeCamera kCam{500.0, 500.0, 319.5, 239.5, 640, 480};

TEST(ObstacleMaskTest, SinglePointProjectsToItsPixel) {
  MaskOptions o;
  o.splat_footprint = false;
  // (u, v) = (500·0.5/2 + 319.5, 500·(−0.25)/2 + 239.5) = (444.5 → 445 (round half away), 177).
  const ObstacleMask m = RenderObstacleMask({{0.5f, -0.25f, 2.0f}}, 0.0, kCam, o);
  EXPECT_EQ(m.points_projected, 1);
  EXPECT_EQ(cv::countNonZero(m.binary), 1);
  EXPECT_EQ(m.binary.at<uint8_t>(177, 445), 255);
  EXPECT_FLOAT_EQ(m.depth.at<float>(177, 445), 2.0f);
  EXPECT_EQ(m.graded.at<uint8_t>(177, 445), 255);
  // 80x60: pixel (445, 177) lies in cell (55, 22); one pixel inflates the whole cell.
  EXPECT_EQ(cv::countNonZero(m.detector), 1);
  EXPECT_EQ(m.detector.at<uint8_t>(22, 55), 1);
  EXPECT_NEAR(m.detector_fraction.at<float>(22, 55), 1.0 / 64.0, 1e-6);
}

TEST(ObstacleMaskTest, NearestWinsAndGradingFollowsDistance) {
  MaskOptions o;
  o.splat_footprint = false;
  const ObstacleMask m =
      RenderObstacleMask({{0.f, 0.f, 4.0f}, {0.f, 0.f, 2.0f}, {0.4f, 0.f, 4.0f}}, 0.0, kCam, o);
  EXPECT_FLOAT_EQ(m.depth.at<float>(240, 320), 2.0f);  // (319.5 → 320, 239.5 → 240)
  EXPECT_EQ(m.graded.at<uint8_t>(240, 320), 255);
  EXPECT_EQ(m.graded.at<uint8_t>(240, 370), 128);  // twice as far: 255·2/4 rounded
}

TEST(ObstacleMaskTest, FootprintSplatCoversTheVoxel) {
  // A voxel of side 0.1 at depth 5 covers 500·0.1/5 = 10 px: u = 319.5 ± 5 holds the centres of
  // pixels 315..324, a 10x10 square.
  const ObstacleMask m = RenderObstacleMask({{0.f, 0.f, 5.0f}}, 0.1, kCam, MaskOptions{});
  EXPECT_EQ(cv::countNonZero(m.binary), 100);
}

// Regression (issue 5): the half-side was rounded down, so a voxel covering 1–2 pixels was drawn
// as one and a row of neighbouring voxels (a far trunk) became a dotted line.
TEST(ObstacleMaskTest, NeighbouringFarVoxelsLeaveNoHoles) {
  // Voxel centroids 0.095 apart at depth 30 (a leaf of 0.1): 1.58 px apart, each covering
  // u ± 0.83 and v ± 0.83 (v = 239.5: rows 239 and 240).
  std::vector<Eigen::Vector3f> row;
  for (int i = 0; i < 10; ++i) row.emplace_back(0.095f * i, 0.f, 30.f);
  const ObstacleMask m = RenderObstacleMask(row, 0.1, kCam, MaskOptions{});
  // From ceil(319.5 − 0.83) = 319 to floor(319.5 + 9·1.583 + 0.83) = 334, every pixel.
  for (int y : {239, 240}) {
    const cv::Mat line = m.binary.row(y);
    EXPECT_EQ(cv::countNonZero(line), 334 - 319 + 1) << "row " << y;
    EXPECT_EQ(line.at<uint8_t>(0, 319), 255);
    EXPECT_EQ(line.at<uint8_t>(0, 334), 255);
  }
  EXPECT_EQ(cv::countNonZero(m.binary), 2 * (334 - 319 + 1));
}

TEST(ObstacleMaskTest, PointsBehindOrOutsideAreIgnored) {
  const ObstacleMask m = RenderObstacleMask(
      {{0.f, 0.f, -3.0f}, {100.f, 0.f, 1.0f}, {0.f, 0.f, 0.0f}}, 0.0, kCam, MaskOptions{});
  EXPECT_EQ(m.points_projected, 0);
  EXPECT_EQ(cv::countNonZero(m.binary), 0);
  EXPECT_EQ(cv::countNonZero(m.detector), 0);
}

TEST(ObstacleMaskTest, NonMultipleSizesAndThreshold) {
  const PinholeCamera cam{300.0, 300.0, 186.5, 123.5, 374, 248};
  MaskOptions o;
  o.splat_footprint = false;
  ObstacleMask m = RenderObstacleMask({}, 0.0, cam, o);
  EXPECT_EQ(cv::countNonZero(m.detector), 0);  // no round-off ghosts at non-integer ratios
  o.detector_min_fraction = 0.5;
  m = RenderObstacleMask({{0.f, 0.f, 2.f}}, 0.0, cam, o);
  EXPECT_EQ(cv::countNonZero(m.detector), 0);  // one pixel of a ~4.7x4.1 cell is below half
  MaskOptions bad;
  bad.detector_width = 0;
  EXPECT_THROW(RenderObstacleMask({}, 0.0, cam, bad), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::ground
