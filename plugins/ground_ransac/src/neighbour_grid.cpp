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

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, double cell, int ring)
    : points_(points), cell_(cell), ring_(ring) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("NeighbourGrid: cell must be > 0");
  if (ring < 1 || ring > 8) throw std::invalid_argument("NeighbourGrid: ring must be in [1, 8]");
  origin_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  for (const auto& p : points) origin_ = origin_.cwiseMin(p.cast<double>());
  // Empty cells below the minimum keep block lookups non-negative (up to a ring of 8).
  origin_ -= Eigen::Vector3d::Constant(8.0 * cell);
  std::vector<uint64_t> keys(points.size());
  for (size_t i = 0; i < points.size(); ++i) keys[i] = KeyOf(points[i]);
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

uint64_t NeighbourGrid::KeyOf(const Eigen::Vector3f& p) const {
  int64_t c[3];
  for (int a = 0; a < 3; ++a)
    c[a] = std::min<int64_t>(kMaxCell - 1,
                             static_cast<int64_t>(std::floor((p[a] - origin_[a]) / cell_)));
  return Pack(c[0], c[1], c[2]);
}

double MeanOfKSmallestDistances(std::vector<float>* squared, int k) {
  if (k < 1 || static_cast<int>(squared->size()) < k)
    throw std::invalid_argument("MeanOfKSmallestDistances: need 1 <= k <= the number of distances");
  std::nth_element(squared->begin(), squared->begin() + (k - 1), squared->end());
  double sum = 0.0;  // the k nearest, in no particular order
  for (int j = 0; j < k; ++j) sum += std::sqrt(static_cast<double>((*squared)[j]));
  return sum / k;
}

std::vector<double> NeighbourGrid::MeanKnnDistancesOf(const std::vector<int>& which, int k,
                                                      int ring, std::vector<int>* uncertified) const {
  if (ring < 1 || ring > 8) throw std::invalid_argument("NeighbourGrid: ring must be in [1, 8]");
  std::vector<double> mean(which.size(), std::numeric_limits<double>::quiet_NaN());
  const uint64_t mask = (uint64_t{1} << kBits) - 1;
  std::vector<float> sq;
  for (size_t w = 0; w < which.size(); ++w) {
    const int i = which[w];
    const Eigen::Vector3f& p = points_[i];
    const uint64_t key = KeyOf(p);
    const int64_t x = static_cast<int64_t>(key & mask);
    const int64_t y = static_cast<int64_t>((key >> kBits) & mask);
    const int64_t z = static_cast<int64_t>((key >> (2 * kBits)) & mask);
    const float margin = BlockMargin(p, ring);
    const float margin_sq = margin * margin;
    sq.clear();
    for (int64_t dz = -ring; dz <= ring; ++dz)
      for (int64_t dy = -ring; dy <= ring; ++dy)
        for (int64_t dx = -ring; dx <= ring; ++dx) {
          const uint64_t kk = Pack(x + dx, y + dy, z + dz);
          const auto it = std::lower_bound(cell_keys_.begin(), cell_keys_.end(), kk);
          if (it == cell_keys_.end() || *it != kk) continue;
          const size_t c = static_cast<size_t>(it - cell_keys_.begin());
          for (int s = cell_begin_[c]; s < cell_begin_[c + 1]; ++s) {
            const int j = order_[s];
            if (j == i) continue;
            const float d = SquaredDistance(p, points_[j]);
            if (d <= margin_sq) sq.push_back(d);
          }
        }
    if (static_cast<int>(sq.size()) < k) {
      if (uncertified) uncertified->push_back(i);
      continue;
    }
    mean[w] = MeanOfKSmallestDistances(&sq, k);
  }
  return mean;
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
    const int64_t R = ring_;
    for (int64_t dz = -R; dz <= R; ++dz)
      for (int64_t dy = -R; dy <= R; ++dy)
        for (int64_t dx = -R; dx <= R; ++dx) {
          auto it = lookup.find(Pack(x + dx, y + dy, z + dz));
          if (it == lookup.end()) continue;
          for (int j = cell_begin_[it->second]; j < cell_begin_[it->second + 1]; ++j)
            candidates.push_back(order_[j]);
        }
    f(cell_begin_[c], cell_begin_[c + 1], candidates);
  }
}

float NeighbourGrid::BlockMargin(const Eigen::Vector3f& p, int ring) const {
  double margin = std::numeric_limits<double>::max();
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - origin_[a]) / cell_;
    const double lo = std::floor(u) - ring, hi = std::floor(u) + ring + 1.0;  // block, cell units
    margin = std::min(margin, std::min(u - lo, hi - u) * cell_);
  }
  // Shave a relative epsilon so float rounding can never certify a neighbour outside the block.
  return static_cast<float>(margin * (1.0 - 1e-5));
}

NeighbourGrid::Neighbourhoods NeighbourGrid::RadiusNeighbourhoods(double radius) const {
  if (!(radius > 0.0) || radius > ring_ * cell_)
    throw std::invalid_argument("NeighbourGrid: radius must be in (0, ring·cell]");
  const float r2 = static_cast<float>(radius * radius);
  const int n = static_cast<int>(points_.size());
  // Pass 1 collects each cell's answers per point, indexed by the point's sorted position s so
  // the CSR can be laid out in point order afterwards.
  std::vector<int> count(n, 0);
  std::vector<std::vector<int>> cell_index(cell_keys_.size());
  std::vector<std::vector<float>> cell_sq(cell_keys_.size());
  std::vector<float> cx, cy, cz;  // the block's candidates, contiguous (cache friendly)
  std::vector<float> dist;
  int cell_no = 0;
  ForEachCell([&](int begin, int end, const std::vector<int>& candidates) {
    const size_t m = candidates.size();
    cx.resize(m), cy.resize(m), cz.resize(m);
    for (size_t j = 0; j < m; ++j) {
      const Eigen::Vector3f& q = points_[candidates[j]];
      cx[j] = q.x(), cy[j] = q.y(), cz[j] = q.z();
    }
    std::vector<int>& out_i = cell_index[cell_no];
    std::vector<float>& out_d = cell_sq[cell_no];
    ++cell_no;
    dist.resize(m);
    for (int s = begin; s < end; ++s) {
      const int i = order_[s];
      const float px = points_[i].x(), py = points_[i].y(), pz = points_[i].z();
      // Distances first (a branch-free loop the compiler vectorises), then the ones within r.
      float* d = dist.data();
      for (size_t j = 0; j < m; ++j) {
        const float dx = px - cx[j], dy = py - cy[j], dz = pz - cz[j];
        d[j] = dx * dx + dy * dy + dz * dz;  // FLANN's L2_Simple order
      }
      int c = 0;
      for (size_t j = 0; j < m; ++j) {
        if (d[j] <= r2) {
          out_i.push_back(candidates[j]);
          out_d.push_back(d[j]);
          ++c;
        }
      }
      count[i] = c;
    }
  });
  Neighbourhoods nb;
  nb.begin.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) nb.begin[i + 1] = nb.begin[i] + count[i];
  nb.index.resize(nb.begin[n]);
  nb.sq.resize(nb.begin[n]);
  for (size_t c = 0; c < cell_keys_.size(); ++c) {
    size_t k = 0;
    for (int s = cell_begin_[c]; s < cell_begin_[c + 1]; ++s) {
      const int i = order_[s];
      std::copy_n(cell_index[c].begin() + k, count[i], nb.index.begin() + nb.begin[i]);
      std::copy_n(cell_sq[c].begin() + k, count[i], nb.sq.begin() + nb.begin[i]);
      k += count[i];
    }
  }
  return nb;
}

}  // namespace trailscope::ground
