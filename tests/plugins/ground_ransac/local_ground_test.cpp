#include "trailscope/ground_ransac/local_ground.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace trailscope::ground_ransac {
namespace {

// A z-up plane through the origin: heights are world z.
const GroundPlane kFloor{Eigen::Vector3d(0.0, 0.0, 1.0), 0.0};

struct Cloud {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> heights;
  void Add(float x, float y, float z) {
    points.emplace_back(x, y, z);
    heights.push_back(z);
  }
};

TEST(LocalGroundTest, FollowsRisingGroundAndIgnoresWhatStandsOnIt) {
  // Ground rising at 10% along y (the plane's in-plane axes are x/y here), a 0.5 m box on it.
  Cloud c;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) c.Add(0.05f * i, 0.05f * j, 0.005f * j);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      c.Add(2.0f + 0.05f * i, 3.0f + 0.05f * j, 0.8f);  // ground 0.30–0.33 below
  LocalGroundOptions o;
  o.cell = 0.5;
  o.max_offset = 1.0;
  const std::vector<float> ref = LocalGroundHeights(c.points, c.heights, kFloor, o);
  ASSERT_EQ(ref.size(), c.points.size());
  for (size_t k = 0; k < 10000; ++k)  // the ground: its reference within a cell's rise of it
    EXPECT_NEAR(ref[k], c.heights[k], 0.5 * 0.1 * 1.5 + 1e-6) << k;
  for (size_t k = 10000; k < ref.size(); ++k)  // the box top: its reference is the ground below
    EXPECT_NEAR(ref[k], 0.31f, 0.1f) << k;
}

TEST(LocalGroundTest, SparseNeighbourhoodsUseThePlane) {
  Cloud c;
  for (int k = 0; k < 5; ++k) c.Add(0.1f * k, 0.0f, 0.3f);
  LocalGroundOptions o;
  o.min_points = 6;
  for (float r : LocalGroundHeights(c.points, c.heights, kFloor, o)) EXPECT_EQ(r, 0.0f);
  o.min_points = 5;
  o.cell = 1.0;  // all five in one cell
  for (float r : LocalGroundHeights(c.points, c.heights, kFloor, o))
    EXPECT_FLOAT_EQ(r, 0.1f);  // clamped to max_offset
}

TEST(LocalGroundTest, OrderOfThePointsDoesNotMatter) {
  Cloud a, b;
  std::vector<Eigen::Vector3f> pts;
  for (int k = 0; k < 400; ++k)
    pts.emplace_back(0.013f * k, std::fmod(0.37f * k, 1.0f), 0.02f * std::sin(0.7f * k));
  for (const auto& p : pts) a.Add(p.x(), p.y(), p.z());
  for (auto it = pts.rbegin(); it != pts.rend(); ++it) b.Add(it->x(), it->y(), it->z());
  const std::vector<float> ra = LocalGroundHeights(a.points, a.heights, kFloor, {});
  const std::vector<float> rb = LocalGroundHeights(b.points, b.heights, kFloor, {});
  for (size_t k = 0; k < pts.size(); ++k) EXPECT_EQ(ra[k], rb[pts.size() - 1 - k]) << k;
}

TEST(LocalGroundTest, OptionsAreChecked) {
  std::string why;
  LocalGroundOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.cell = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("cell"), std::string::npos) << why;
  o = {};
  o.quantile = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("quantile"), std::string::npos) << why;
  o = {};
  o.max_offset = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_offset"), std::string::npos) << why;
}

}  // namespace
}  // namespace trailscope::ground_ransac
