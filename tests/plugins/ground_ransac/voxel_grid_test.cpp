#include "trailscope/ground_ransac/voxel_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace trailscope::ground_ransac {
namespace {

TEST(VoxelGridTest, CentroidPerOccupiedLeaf) {
  // Two points in one leaf, one alone in another, one NaN.
  const std::vector<Eigen::Vector3f> pts = {{0.1f, 0.1f, 0.1f},
                                            {0.3f, 0.3f, 0.3f},
                                            {1.5f, 0.1f, 0.1f},
                                            {std::numeric_limits<float>::quiet_NaN(), 0.f, 0.f}};
  const VoxelGridResult r = VoxelGridDownsample(pts, 1.0, true);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.centroids.size(), 2u);
  EXPECT_TRUE(r.centroids[0].isApprox(Eigen::Vector3f(0.2f, 0.2f, 0.2f)));
  EXPECT_TRUE(r.centroids[1].isApprox(Eigen::Vector3f(1.5f, 0.1f, 0.1f)));
  EXPECT_EQ(r.point_to_voxel, (std::vector<int32_t>{0, 0, 1, -1}));
}

TEST(VoxelGridTest, DenseGridCountsMatchAnalytic) {
  // A 100x100 grid of spacing 0.01 in a plane, leaf 0.1: exactly 10x10 occupied leaves.
  // A corner point pins the grid origin at 0 so every grid point sits mid-leaf.
  std::vector<Eigen::Vector3f> pts = {{0.0f, 0.0f, 2.0f}};
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) pts.emplace_back(0.005f + 0.01f * i, 0.005f + 0.01f * j, 2.0f);
  const VoxelGridResult r = VoxelGridDownsample(pts, 0.1);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.centroids.size(), 100u);
}

TEST(VoxelGridTest, EmptyAndHugeExtent) {
  EXPECT_TRUE(VoxelGridDownsample({}, 0.1).centroids.empty());
  const VoxelGridResult r = VoxelGridDownsample({{0, 0, 0}, {1e6f, 0, 0}}, 0.01);
  EXPECT_FALSE(r.ok);
  EXPECT_THROW(VoxelGridDownsample({}, 0.0), std::invalid_argument);
}

// The point-budget step re-grids centroids with their point counts: weighted means and summed
// weights, and the weights of a first pass are its point counts.
TEST(VoxelGridTest, WeightedCentroidsAndCounts) {
  const VoxelGridResult first = VoxelGridDownsample(
      {{0.1f, 0.1f, 0.1f}, {0.3f, 0.1f, 0.1f}, {0.2f, 0.4f, 0.1f}, {2.1f, 0.1f, 0.1f}}, 1.0);
  ASSERT_EQ(first.centroids.size(), 2u);
  EXPECT_EQ(first.weights, (std::vector<double>{3.0, 1.0}));
  const VoxelGridResult w =
      VoxelGridDownsampleWeighted({{0.f, 0.f, 0.f}, {0.5f, 0.f, 0.f}}, {1.0, 3.0}, 1.0);
  ASSERT_EQ(w.centroids.size(), 1u);
  EXPECT_NEAR(w.centroids[0].x(), 0.375f, 1e-6f);
  EXPECT_EQ(w.weights[0], 4.0);
  // Re-gridding the first pass at a leaf holding everything gives the centroid of all raw points.
  const VoxelGridResult all = VoxelGridDownsampleWeighted(first.centroids, first.weights, 10.0);
  ASSERT_EQ(all.centroids.size(), 1u);
  EXPECT_NEAR(all.centroids[0].x(), (0.1f + 0.3f + 0.2f + 2.1f) / 4, 1e-6f);
  EXPECT_NEAR(all.centroids[0].y(), (0.1f + 0.1f + 0.4f + 0.1f) / 4, 1e-6f);
  EXPECT_THROW(VoxelGridDownsampleWeighted({{0.f, 0.f, 0.f}}, {}, 1.0), std::invalid_argument);
  EXPECT_THROW(VoxelGridDownsampleWeighted({{0.f, 0.f, 0.f}}, {0.0}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::ground_ransac
