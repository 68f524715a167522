#include "trailscope/ground_ransac/neighbour_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace trailscope::ground {
namespace {

constexpr int kBits = 21;
constexpr int64_t kMaxCell = (int64_t{1} << kBits) - 1;

uint64_t Pack(int64_t x, int64_t y, int64_t z) {
  return static_cast<uint64_t>(x) | (static_cast<uint64_t>(y) << kBits) |
         (static_cast<uint64_t>(z) << (2 * kBits));
}

// Squared distance in float with FLANN's L2_Simple summation order, so the answers equal a
// kd-tree's bit for bit.
inline float SquaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  const float dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
  return dx * dx + dy * dy + dz * dz;
}

}  // namespace

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, double cell)
    : points_(points), cell_(cell) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("NeighbourGrid: cell must be > 0");
  origin_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  for (const auto& p : points) origin_ = origin_.cwiseMin(p.cast<double>());
  // One empty ring of cells below the minimum keeps block lookups non-negative.
  origin_ -= Eigen::Vector3d::Constant(cell);
  std::vector<uint64_t> keys(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    int64_t c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::min<int64_t>(
          kMaxCell - 1, static_cast<int64_t>(std::floor((points[i][a] - origin_[a]) / cell)));
    keys[i] = Pack(c[0], c[1], c[2]);
  }
  order_.resize(points.size());
  std::iota(order_.begin(), order_.end(), 0);
  std::sort(order_.begin(), order_.end(), [&](int a, int b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  });
  for (size_t i = 0; i < order_.size(); ++i) {
    const uint64_t k = keys[order_[i]];
    if (cell_keys_.empty() || cell_keys_.back() != k) {
      cell_keys_.push_back(k);
      cell_begin_.push_back(static_cast<int>(i));
    }
  }
  cell_begin_.push_back(static_cast<int>(order_.size()));
}

void NeighbourGrid::ForEachCell(
    const std::function<void(int, int, const std::vector<int>&)>& f) const {
  std::unordered_map<uint64_t, int> lookup;
  lookup.reserve(cell_keys_.size() * 2);
  for (size_t i = 0; i < cell_keys_.size(); ++i) lookup.emplace(cell_keys_[i], static_cast<int>(i));
  const uint64_t mask = (uint64_t{1} << kBits) - 1;
  std::vector<int> candidates;
  for (size_t c = 0; c < cell_keys_.size(); ++c) {
    const int64_t x = static_cast<int64_t>(cell_keys_[c] & mask);
    const int64_t y = static_cast<int64_t>((cell_keys_[c] >> kBits) & mask);
    const int64_t z = static_cast<int64_t>((cell_keys_[c] >> (2 * kBits)) & mask);
    candidates.clear();
    for (int64_t dz = -1; dz <= 1; ++dz)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dx = -1; dx <= 1; ++dx) {
          auto it = lookup.find(Pack(x + dx, y + dy, z + dz));
          if (it == lookup.end()) continue;
          for (int j = cell_begin_[it->second]; j < cell_begin_[it->second + 1]; ++j)
            candidates.push_back(order_[j]);
        }
    f(cell_begin_[c], cell_begin_[c + 1], candidates);
  }
}

float NeighbourGrid::BlockMargin(const Eigen::Vector3f& p) const {
  double margin = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - origin_[a]) / cell_;
    const double lo = std::floor(u) - 1.0, hi = std::floor(u) + 2.0;  // block in cell units
    margin = std::min(margin, std::min(u - lo, hi - u) * cell_);
  }
  // Shave a relative epsilon so float rounding can never certify a neighbour outside the block.
  return static_cast<float>(margin * (1.0 - 1e-5));
}

std::vector<double> NeighbourGrid::MeanKnnDistances(int k, std::vector<int>* uncertified) const {
  std::vector<double> mean(points_.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<float> sq;
  ForEachCell([&](int begin, int end, const std::vector<int>& candidates) {
    for (int s = begin; s < end; ++s) {
      const int i = order_[s];
      const Eigen::Vector3f& p = points_[i];
      // Only neighbours within the block margin can certify an answer: keep just those.
      const float margin = BlockMargin(p);
      const float margin_sq = margin * margin;
      sq.clear();
      for (int j : candidates) {
        if (j == i) continue;
        const float d = SquaredDistance(p, points_[j]);
        if (d <= margin_sq) sq.push_back(d);
      }
      const bool certified = static_cast<int>(sq.size()) >= k;
      if (certified) std::nth_element(sq.begin(), sq.begin() + (k - 1), sq.end());
      if (!certified) {
        if (uncertified) uncertified->push_back(i);
        continue;
      }
      double sum = 0.0;  // the k nearest, in no particular order
      for (int j = 0; j < k; ++j) sum += std::sqrt(static_cast<double>(sq[j]));
      mean[i] = sum / k;
    }
  });
  if (uncertified) std::sort(uncertified->begin(), uncertified->end());
  return mean;
}

void NeighbourGrid::ForEachRadiusNeighbourhood(
    double radius,
    const std::function<void(int, const std::vector<int>&, const std::vector<float>&)>& visit)
    const {
  if (!(radius > 0.0) || radius > cell_)
    throw std::invalid_argument("NeighbourGrid: radius must be in (0, cell]");
  const float r2 = static_cast<float>(radius * radius);
  std::vector<int> idx;
  std::vector<float> sq;
  ForEachCell([&](int begin, int end, const std::vector<int>& candidates) {
    for (int s = begin; s < end; ++s) {
      const int i = order_[s];
      const Eigen::Vector3f& p = points_[i];
      idx.clear();
      sq.clear();
      for (int j : candidates) {
        const float d = SquaredDistance(p, points_[j]);
        if (d <= r2) {
          idx.push_back(j);
          sq.push_back(d);
        }
      }
      visit(i, idx, sq);
    }
  });
}

}  // namespace trailscope::ground
