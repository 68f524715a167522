#include "trailscope/ground_ransac/obstacle_mask.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace trailscope::ground_ransac {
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

// Beyond the paper: on keyframes the image's own depth clears footprint pixels where the camera saw
// a surface behind the obstacle (the square splat overhanging the silhouette).
TEST(ObstacleMaskTest, FootprintPixelsSeenThroughAreNotDrawn) {
  // The 10x10 footprint of FootprintSplatCoversTheVoxel (pixels 315..324, depth 5, leaf 0.1).
  const std::vector<Eigen::Vector3f> voxel = {{0.f, 0.f, 5.0f}};
  cv::Mat seen(480, 640, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  // Columns 320..324 see a wall 10 m away; column 315 sees the obstacle itself (depth 5.1, within
  // two leaves); 316..319 have no depth.
  seen(cv::Rect(320, 0, 5, 480)) = 1.0f / 10.0f;
  seen(cv::Rect(315, 0, 1, 480)) = 1.0f / 5.1f;
  const ObstacleMask m = RenderObstacleMask(voxel, 0.1, kCam, MaskOptions{}, &seen);
  EXPECT_EQ(cv::countNonZero(m.binary), 50);  // columns 315..319
  EXPECT_EQ(m.binary.at<uint8_t>(240, 315), 255);
  EXPECT_EQ(m.binary.at<uint8_t>(240, 319), 255);
  EXPECT_EQ(m.binary.at<uint8_t>(240, 320), 0);
  // Just inside the tolerance (5 + 2 leaves = 5.2 m): still drawn.
  seen(cv::Rect(320, 0, 5, 480)) = 1.0f / 5.19f;
  EXPECT_EQ(cv::countNonZero(RenderObstacleMask(voxel, 0.1, kCam, MaskOptions{}, &seen).binary),
            100);
  // Behind, but not clearly (2σ of the seen inverse depth reaches 1/5.2): drawn.
  seen(cv::Rect(320, 0, 5, 480)) = 1.0f / 6.0f;
  cv::Mat var(480, 640, CV_32F, cv::Scalar(0.0f));
  var(cv::Rect(320, 0, 5, 480)) = std::pow(0.5f * (1.0f / 5.2f - 1.0f / 6.0f) + 1e-4f, 2.0f);
  EXPECT_EQ(
      cv::countNonZero(RenderObstacleMask(voxel, 0.1, kCam, MaskOptions{}, &seen, &var).binary),
      100);
  // A farther obstacle seen through the overhang is drawn there (the near footprint does not hide
  // it).
  seen(cv::Rect(320, 0, 5, 480)) = 1.0f / 10.0f;
  const ObstacleMask two =
      RenderObstacleMask({{0.f, 0.f, 5.0f}, {0.05f, 0.f, 10.0f}}, 0.1, kCam, MaskOptions{}, &seen);
  EXPECT_FLOAT_EQ(two.depth.at<float>(240, 322), 10.0f);
  EXPECT_FLOAT_EQ(two.depth.at<float>(240, 317), 5.0f);
  // Off: the paper's splat, every footprint pixel.
  MaskOptions off;
  off.clear_seen_through = false;
  EXPECT_EQ(cv::countNonZero(RenderObstacleMask(voxel, 0.1, kCam, off, &seen).binary), 100);
  // A dense map saw nothing in range where it has no depth (sky); a semi-dense one says nothing.
  EXPECT_EQ(cv::countNonZero(
                RenderObstacleMask(voxel, 0.1, kCam, MaskOptions{}, &seen, nullptr, true).binary),
            10);
  MaskOptions keep_missing;
  keep_missing.dense_missing_depth_is_free = false;
  EXPECT_EQ(cv::countNonZero(
                RenderObstacleMask(voxel, 0.1, kCam, keep_missing, &seen, nullptr, true).binary),
            50);
  // Malformed depth is an error, not a silent mask.
  const cv::Mat wrong(10, 10, CV_32F, cv::Scalar(0.1f));
  EXPECT_THROW(RenderObstacleMask(voxel, 0.1, kCam, MaskOptions{}, &wrong), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::ground_ransac
