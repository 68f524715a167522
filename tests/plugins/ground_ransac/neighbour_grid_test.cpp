#include "trailscope/ground_ransac/neighbour_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

namespace trailscope::ground_ransac {
namespace {

// Brute force: the mean distance to the k nearest other points (PCL's statistic).
double BruteMeanKnn(const std::vector<Eigen::Vector3f>& pts, size_t i, int k) {
  std::vector<double> d;
  for (size_t j = 0; j < pts.size(); ++j)
    if (j != i) d.push_back(std::sqrt(static_cast<double>((pts[i] - pts[j]).squaredNorm())));
  std::sort(d.begin(), d.end());
  double sum = 0.0;
  for (int j = 0; j < k; ++j) sum += d[j];
  return sum / k;
}

// A voxel-grid-like cloud: a jittered surface at one point per leaf, a thin "trunk", small far
// clusters and isolated points far away (these need the wider rings, the bounded exhaustive
// search and the coarse grids).
std::vector<Eigen::Vector3f> MixedCloud(uint32_t seed, int isolated) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<Eigen::Vector3f> pts;
  const float leaf = 0.02f;
  for (int a = 0; a < 60; ++a)
    for (int b = 0; b < 60; ++b)
      if (u(rng) > -0.3f)  // holes
        pts.emplace_back((a + 0.3f * u(rng)) * leaf, 0.01f * u(rng), (b + 0.3f * u(rng)) * leaf);
  for (int h = 0; h < 150; ++h)  // a trunk: a line of points two leaves wide
    for (int w = 0; w < 2; ++w)
      pts.emplace_back(0.5f + w * leaf, -h * leaf, 0.6f + 0.2f * leaf * u(rng));
  for (int c = 0; c < 6; ++c) {  // far clusters of ~30 points (fewer than k + 1)
    const Eigen::Vector3f centre(3.0f * u(rng), -1.0f + u(rng), 4.0f + 6.0f * u(rng));
    for (int q = 0; q < 30; ++q)
      pts.push_back(centre + Eigen::Vector3f(u(rng), u(rng), u(rng)) * 0.1f);
  }
  for (int q = 0; q < isolated; ++q)
    pts.emplace_back(40.0f * u(rng), 40.0f * u(rng), 40.0f * u(rng));
  return pts;
}

TEST(NeighbourGridTest, MeanKnnDistancesEqualBruteForce) {
  for (int isolated : {0, 20, 400}) {
    SCOPED_TRACE(::testing::Message() << isolated << " isolated points");
    const auto pts = MixedCloud(5 + isolated, isolated);
    const double r = 4.5 * 0.02;
    const NeighbourGrid grid(pts, r / 2, 2);
    for (int k : {1, 8, 40}) {
      NeighbourGrid::Neighbourhoods nb;
      const std::vector<double> mean = grid.MeanKnnDistances(k, &nb);
      ASSERT_EQ(mean.size(), pts.size());
      int worst = -1;
      double worst_err = 0.0;
      // Every 5th point of the surface and trunk, and every far one (the wider searches).
      const size_t far_from = pts.size() - isolated - 180;
      for (size_t i = 0; i < pts.size(); i += (i < far_from ? 5 : 1)) {
        const double truth = BruteMeanKnn(pts, i, k);
        const double err = std::abs(mean[i] - truth) / std::max(truth, 1e-12);
        if (!(err <= worst_err)) worst_err = err, worst = static_cast<int>(i);
      }
      EXPECT_LT(worst_err, 1e-6) << "k " << k << " worst point " << worst;
      // The wider searches answer exactly what PCL's k-nearest search would.
      const std::vector<int> which = {0, static_cast<int>(pts.size()) - 1, 7};
      const std::vector<double> some = grid.MeanKnnDistancesOf(which, k);
      for (size_t w = 0; w < which.size(); ++w)
        EXPECT_NEAR(some[w], BruteMeanKnn(pts, which[w], k), 1e-6 * some[w] + 1e-12);
    }
  }
}

TEST(NeighbourGridTest, NeighbourhoodsAreExactlyThePointsWithinTheRadius) {
  const auto pts = MixedCloud(3, 50);
  const double r = 0.09;
  const NeighbourGrid grid(pts, r / 2, 2);
  NeighbourGrid::Neighbourhoods nb;
  grid.MeanKnnDistances(40, &nb);
  const float r2 = static_cast<float>(r * r);
  for (size_t i = 0; i < pts.size(); i += 7) {
    std::set<int> truth, found;
    for (size_t j = 0; j < pts.size(); ++j) {
      const Eigen::Vector3f d = pts[i] - pts[j];
      if (d.x() * d.x() + d.y() * d.y() + d.z() * d.z() <= r2) truth.insert(static_cast<int>(j));
    }
    for (int j = nb.begin[i]; j < nb.end[i]; ++j) {
      found.insert(nb.index[j]);
      EXPECT_FLOAT_EQ(nb.sq[j], (pts[i] - pts[nb.index[j]]).squaredNorm());
    }
    EXPECT_EQ(found, truth) << "point " << i;
    EXPECT_TRUE(found.count(static_cast<int>(i)));
  }
}

TEST(NeighbourGridTest, FewerPointsThanKGiveNaN) {
  const std::vector<Eigen::Vector3f> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const NeighbourGrid grid(pts, 0.5, 2);
  const auto two = grid.MeanKnnDistances(2);
  EXPECT_NEAR(two[0], 1.0, 1e-9);
  EXPECT_NEAR(two[1], (1.0 + std::sqrt(2.0)) / 2, 1e-9);
  for (double m : grid.MeanKnnDistances(3)) EXPECT_TRUE(std::isnan(m));
}

TEST(NeighbourGridTest, MeanOfKSmallestBoundedEqualsSorting) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  SelectScratch scratch;
  for (int n : {1, 2, 41, 64, 300}) {
    std::vector<float> d(n);
    for (float& x : d) x = u(rng) * u(rng);
    if (n > 4) d[1] = d[2] = d[3];  // ties
    std::vector<float> sorted = d;
    std::sort(sorted.begin(), sorted.end());
    for (int k : {1, n / 2 + 1, n}) {
      if (k < 1 || k > n) continue;
      double truth = 0.0;
      for (int j = 0; j < k; ++j) truth += std::sqrt(static_cast<double>(sorted[j]));
      truth /= k;
      EXPECT_NEAR(MeanOfKSmallestBounded(d.data(), n, k, 1.0f, &scratch), truth, 1e-12)
          << "n " << n << " k " << k;
    }
  }
  EXPECT_THROW(MeanOfKSmallestBounded(nullptr, 2, 3, 1.0f, &scratch), std::invalid_argument);
}

}  // namespace
}  // namespace trailscope::ground_ransac
