#include "trailscope/ground_ransac/neighbour_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace trailscope::ground_ransac {
namespace {

constexpr int kBits = 21;
constexpr int64_t kMaxCell = (int64_t{1} << kBits) - 1;
constexpr uint64_t kMask = (uint64_t{1} << kBits) - 1;
// Widest block of the ring-by-ring search; the grid's origin keeps this many empty cells below
// the cloud so that block lookups never go negative.
constexpr int kMaxRing = 8;
// The wider searches: rings up to kLevelRings on one grid, then the same on a grid of cells
// kCoarsen times as wide (a block of few rows again), and so on until one block holds the whole
// cloud. On depth_lsd clouds, where many voxels are too sparse for their own block, 4 and 4 were
// faster than rings up to 8 and one 8x coarser grid
// (docs/notes/2026-12-14-ground-ransac-options.md).
constexpr int kLevelRings = 4;
constexpr int kCoarsen = 4;

uint64_t Pack(int64_t x, int64_t y, int64_t z) {
  return static_cast<uint64_t>(x) | (static_cast<uint64_t>(y) << kBits) |
         (static_cast<uint64_t>(z) << (2 * kBits));
}

void Unpack(uint64_t key, int64_t* x, int64_t* y, int64_t* z) {
  *x = static_cast<int64_t>(key & kMask);
  *y = static_cast<int64_t>((key >> kBits) & kMask);
  *z = static_cast<int64_t>((key >> (2 * kBits)) & kMask);
}

// Sum of the square roots of the k smallest of d[0, n) (all in [0, bound], bound > 0, 1 <= k <=
// n). Bucket b(d) = min(B − 1, ⌊d·B/bound⌋) is monotonic in d, so the k smallest are every entry
// of the buckets below the "pivot" bucket, where the running count reaches k, plus the few
// smallest of the pivot bucket, which alone is ordered (the 41 smallest of ~64 in four linear
// passes; faster than nth_element over all of them,
// docs/notes/2026-12-14-ground-ransac-options.md). The passes avoid data-dependent branches except
// the rare pivot-bucket test, and the sum runs in four independent chains.
double SumSqrtOfKSmallest(const float* d, int n, int k, float bound, SelectScratch* scratch) {
  if (k == n) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += std::sqrt(static_cast<double>(d[j]));
    return sum;
  }
  constexpr int kBuckets = 32;
  const float scale = static_cast<float>(kBuckets) / bound;
  if (static_cast<int>(scratch->bucket.size()) < n) {
    scratch->bucket.resize(n);
    scratch->pivot.resize(n);
    scratch->below.resize(n);
  }
  uint8_t* bucket = scratch->bucket.data();
  for (int j = 0; j < n; ++j)
    bucket[j] = static_cast<uint8_t>(std::min(kBuckets - 1, static_cast<int>(d[j] * scale)));
  int count0[kBuckets] = {}, count1[kBuckets] = {};  // two histograms: no store-load chains
  int j = 0;
  for (; j + 1 < n; j += 2) ++count0[bucket[j]], ++count1[bucket[j + 1]];
  if (j < n) ++count0[bucket[j]];
  int pivot = 0, below = 0;
  while (below + count0[pivot] + count1[pivot] < k) below += count0[pivot] + count1[pivot], ++pivot;
  float* in_pivot = scratch->pivot.data();
  int m = 0;
  for (j = 0; j < n; ++j)
    if (bucket[j] == pivot) in_pivot[m++] = d[j];
  const int need = k - below;  // 1 <= need <= m
  std::nth_element(in_pivot, in_pivot + (need - 1), in_pivot + m);
  float* small = scratch->below.data();
  int s = 0;
  for (j = 0; j < n; ++j) {
    small[s] = d[j];
    s += bucket[j] < pivot;
  }
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  for (j = 0; j + 3 < s; j += 4) {
    s0 += std::sqrt(static_cast<double>(small[j]));
    s1 += std::sqrt(static_cast<double>(small[j + 1]));
    s2 += std::sqrt(static_cast<double>(small[j + 2]));
    s3 += std::sqrt(static_cast<double>(small[j + 3]));
  }
  for (; j < s; ++j) s0 += std::sqrt(static_cast<double>(small[j]));
  for (j = 0; j < need; ++j) s1 += std::sqrt(static_cast<double>(in_pivot[j]));
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

double MeanOfKSmallestBounded(const float* squared, int n, int k, float bound,
                              SelectScratch* scratch) {
  if (k < 1 || n < k) throw std::invalid_argument("MeanOfKSmallestBounded: need 1 <= k <= n");
  if (!(bound > 0.0f)) {  // every entry is 0
    return 0.0;
  }
  return SumSqrtOfKSmallest(squared, n, k, bound, scratch) / k;
}

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, double cell, int ring)
    : cell_(cell), ring_(ring) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw std::invalid_argument("NeighbourGrid: cell must be > 0");
  if (ring < 1 || ring > kMaxRing)
    throw std::invalid_argument("NeighbourGrid: ring must be in [1, 8]");
  origin_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -origin_;
  for (const auto& p : points) {
    origin_ = origin_.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  origin_ -= Eigen::Vector3d::Constant(kMaxRing * cell);
  if (!points.empty() && ((hi - origin_) / cell).maxCoeff() > kMaxCell - 2 * kMaxRing - 4)
    throw std::invalid_argument("NeighbourGrid: the cloud spans too many cells");
  const size_t n = points.size();
  // (key, index) pairs sorted directly: the same order as sorting indices by key then index,
  // without a cache miss per comparison.
  std::vector<std::pair<uint64_t, int>> keyed(n);
  for (size_t i = 0; i < n; ++i) keyed[i] = {KeyOf(points[i]), static_cast<int>(i)};
  std::sort(keyed.begin(), keyed.end());
  std::vector<uint64_t> keys(n);
  for (size_t i = 0; i < n; ++i) keys[i] = keyed[i].first;
  order_.resize(n);
  for (size_t s = 0; s < n; ++s) order_[s] = keyed[s].second;
  xs_.resize(n), ys_.resize(n), zs_.resize(n), position_.resize(n);
  for (size_t s = 0; s < n; ++s) {
    const int i = order_[s];
    xs_[s] = points[i].x(), ys_[s] = points[i].y(), zs_[s] = points[i].z();
    position_[i] = static_cast<int>(s);
    const uint64_t k = keys[s];
    if (cell_keys_.empty() || cell_keys_.back() != k) {
      cell_keys_.push_back(k);
      cell_begin_.push_back(static_cast<int>(s));
    }
  }
  cell_begin_.push_back(static_cast<int>(n));
}

int NeighbourGrid::CellOf(int s) const {
  return static_cast<int>(std::upper_bound(cell_begin_.begin(), cell_begin_.end(), s) -
                          cell_begin_.begin()) -
         1;
}

uint64_t NeighbourGrid::KeyOf(const Eigen::Vector3f& p) const {
  int64_t c[3];
  for (int a = 0; a < 3; ++a) c[a] = static_cast<int64_t>(std::floor((p[a] - origin_[a]) / cell_));
  return Pack(c[0], c[1], c[2]);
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

void NeighbourGrid::BlockSpans(uint64_t key, int r, std::vector<std::pair<int, int>>* spans,
                               std::vector<size_t>* cursors) const {
  int64_t x, y, z;
  Unpack(key, &x, &y, &z);
  spans->clear();
  const size_t cells = cell_keys_.size();
  const size_t rows = static_cast<size_t>((2 * r + 1) * (2 * r + 1));
  if (cursors->size() != rows) cursors->assign(rows, 0);
  size_t row = 0;
  for (int64_t dz = -r; dz <= r; ++dz)
    for (int64_t dy = -r; dy <= r; ++dy, ++row) {
      // Cells (x − r .. x + r, y + dy, z + dz) are consecutive keys, so consecutive cells.
      const uint64_t lo = Pack(x - r, y + dy, z + dz), hi = Pack(x + r, y + dy, z + dz);
      // First cell with key >= lo, galloping forward from where this row's search ended for the
      // previous (smaller) key; a binary search of everything when the keys came out of order.
      size_t a = (*cursors)[row];
      if (a > 0 && cell_keys_[a - 1] >= lo) {
        a = static_cast<size_t>(std::lower_bound(cell_keys_.begin(), cell_keys_.end(), lo) -
                                cell_keys_.begin());
      } else {
        size_t step = 1, prev = a;
        while (a < cells && cell_keys_[a] < lo) {
          prev = a + 1;
          a = std::min(cells, a + step);
          step *= 2;
        }
        a = static_cast<size_t>(
            std::lower_bound(cell_keys_.begin() + prev, cell_keys_.begin() + a, lo) -
            cell_keys_.begin());
      }
      (*cursors)[row] = a;
      size_t b = a;
      while (b < cells && cell_keys_[b] <= hi) ++b;  // at most 2r + 1 cells
      if (a == b) continue;
      spans->emplace_back(cell_begin_[a], cell_begin_[b]);
    }
}

void NeighbourGrid::MeanKnnByRings(const int* positions, int count, int k, int first_ring,
                                   double* mean, float* upper, std::vector<float>* d,
                                   SelectScratch* scratch,
                                   std::vector<std::vector<size_t>>* ring_cursors) const {
  const int n = static_cast<int>(order_.size());
  // All positions lie in one cell, so one block per ring serves them all.
  const uint64_t key =
      KeyOf(Eigen::Vector3f(xs_[positions[0]], ys_[positions[0]], zs_[positions[0]]));
  std::vector<std::pair<int, int>> spans;
  std::vector<char> done(count, 0);
  std::vector<std::vector<size_t>>& cursors = *ring_cursors;
  int left = count;
  for (int w = 0; w < count; ++w) {
    mean[w] = std::numeric_limits<double>::quiet_NaN();
    upper[w] = std::numeric_limits<float>::infinity();
  }
  // The k nearest others are the k + 1 nearest including the point itself (distance 0).
  for (int r = first_ring; r <= kLevelRings && left > 0; ++r) {
    BlockSpans(key, r, &spans, &cursors[r]);
    int in_block = 0;
    for (const auto& [a, b] : spans) in_block += b - a;
    for (int w = 0; w < count; ++w) {
      if (done[w]) continue;
      const int s = positions[w];
      const float px = xs_[s], py = ys_[s], pz = zs_[s];
      const float margin = BlockMargin(Eigen::Vector3f(px, py, pz), r);
      // The block holds the whole cloud: every distance is known, whatever the margin.
      const float m2 = in_block == n ? std::numeric_limits<float>::max() : margin * margin;
      if (static_cast<int>(d->size()) < in_block) d->resize(in_block);
      float* out = d->data();
      int within = 0;
      float farthest = 0.0f;
      for (const auto& [a, b] : spans)
        for (int j = a; j < b; ++j) {  // branch-free compaction of the ones within the margin
          const float dx = px - xs_[j], dy = py - ys_[j], dz = pz - zs_[j];
          const float q = dx * dx + dy * dy + dz * dz;  // FLANN's L2_Simple order
          out[within] = q;
          const bool in = q <= m2;
          within += in;
          farthest = std::max(farthest, in ? q : 0.0f);
        }
      if (within < k + 1) {
        if (r == kLevelRings && in_block >= k + 1) {
          // Not certified even by the widest block, but its k + 1 nearest bound the true ones:
          // the exhaustive search need only select among the points nearer than that.
          int t = 0;
          for (const auto& [a, b] : spans)
            for (int j = a; j < b; ++j) {
              const float dx = px - xs_[j], dy = py - ys_[j], dz = pz - zs_[j];
              out[t++] = dx * dx + dy * dy + dz * dz;
            }
          std::nth_element(out, out + k, out + t);
          upper[w] = out[k];
        }
        continue;
      }
      mean[w] =
          farthest > 0.0f ? SumSqrtOfKSmallest(out, within, k + 1, farthest, scratch) / k : 0.0;
      done[w] = 1;
      --left;
    }
  }
}

void NeighbourGrid::MeanKnnOfPositions(const std::vector<int>& positions, int k, int first_ring,
                                       std::vector<double>* mean,
                                       const std::vector<int>* first_rings) const {
  const int n = static_cast<int>(order_.size());
  mean->assign(positions.size(), std::numeric_limits<double>::quiet_NaN());
  if (n < k + 1) return;
  std::vector<float> d;
  SelectScratch scratch;
  std::vector<int> left;       // indices into `positions` more isolated than kLevelRings rings
  std::vector<int> next_ring;  // for each of `left`: the ring to start at on the coarser grid
  std::vector<std::vector<size_t>> ring_cursors(kLevelRings + 1);  // per ring, per row
  std::vector<float> upper(positions.size(), std::numeric_limits<float>::infinity());
  // Groups of positions in one cell share their blocks (the grid's callers pass them sorted).
  for (size_t w = 0; w < positions.size();) {
    size_t e = w + 1;
    const int c = CellOf(positions[w]);
    while (e < positions.size() && CellOf(positions[e]) == c) ++e;
    int ring = first_ring;
    if (first_rings != nullptr)
      ring = *std::min_element(first_rings->begin() + w, first_rings->begin() + e);
    if (ring <= kLevelRings)
      MeanKnnByRings(positions.data() + w, static_cast<int>(e - w), k, ring, mean->data() + w,
                     upper.data() + w, &d, &scratch, &ring_cursors);
    for (size_t v = w; v < e; ++v)
      if (std::isnan((*mean)[v])) {
        left.push_back(static_cast<int>(v));
        // Estimated to need ring r here: ring ⌈r / kCoarsen⌉ there.
        const int r = first_rings != nullptr ? (*first_rings)[v] : first_ring;
        next_ring.push_back(std::max(1, (r + kCoarsen - 1) / kCoarsen));
      }
    w = e;
  }
  if (left.empty()) return;
  constexpr size_t kMaxExhaustive = 64;  // below this, all points are cheaper than a grid
  if (left.size() <= kMaxExhaustive) {
    for (int w : left) {
      // Bounded when the widest block held k + 1 points: keep only the ones within the bound.
      const float u = upper[w];
      const int s = positions[w];
      d.resize(n);
      int c = 0;
      float farthest = 0.0f;
      for (int j = 0; j < n; ++j) {  // branch-free compaction
        const float dx = xs_[s] - xs_[j], dy = ys_[s] - ys_[j], dz = zs_[s] - zs_[j];
        const float q = dx * dx + dy * dy + dz * dz;  // FLANN's L2_Simple order
        d[c] = q;
        const bool in = q <= u;
        c += in;
        farthest = std::max(farthest, in ? q : 0.0f);
      }
      (*mean)[w] =
          farthest > 0.0f ? SumSqrtOfKSmallest(d.data(), c, k + 1, farthest, &scratch) / k : 0.0;
    }
    return;
  }
  // Many isolated points: the same search on a grid of cells kCoarsen times as wide (each level
  // exact; the cells grow until one block holds the whole cloud).
  std::vector<Eigen::Vector3f> pts(n);
  for (int s = 0; s < n; ++s) pts[order_[s]] = Eigen::Vector3f(xs_[s], ys_[s], zs_[s]);
  const NeighbourGrid coarse(pts, kCoarsen * cell_, 1);
  // In the coarse grid's order, so the points of one coarse cell come together.
  std::vector<std::pair<int, int>> by_position(left.size());  // (coarse position, v)
  for (size_t v = 0; v < left.size(); ++v)
    by_position[v] = {coarse.position_[order_[positions[left[v]]]], static_cast<int>(v)};
  std::sort(by_position.begin(), by_position.end());
  std::vector<int> coarse_positions(left.size()), coarse_rings(left.size());
  for (size_t v = 0; v < left.size(); ++v) {
    coarse_positions[v] = by_position[v].first;
    coarse_rings[v] = next_ring[by_position[v].second];
  }
  std::vector<double> m;
  coarse.MeanKnnOfPositions(coarse_positions, k, 1, &m, &coarse_rings);
  for (size_t v = 0; v < left.size(); ++v) (*mean)[left[by_position[v].second]] = m[v];
}

std::vector<double> NeighbourGrid::MeanKnnDistancesOf(const std::vector<int>& which, int k,
                                                      int first_ring) const {
  if (first_ring < 1 || first_ring > kMaxRing)
    throw std::invalid_argument("NeighbourGrid: ring must be in [1, 8]");
  if (k < 1) throw std::invalid_argument("NeighbourGrid: k must be >= 1");
  std::vector<int> positions(which.size());
  for (size_t w = 0; w < which.size(); ++w) positions[w] = position_.at(which[w]);
  std::vector<double> mean;
  MeanKnnOfPositions(positions, k, first_ring, &mean);
  return mean;
}

template <typename PerCell>
void NeighbourGrid::SweepBlocks(PerCell per_cell) const {
  // Rows of the block: (dy, dz) in [−ring, ring]², each the cells x − ring .. x + ring. Cells are
  // visited in key order and a row's first key is the cell's key plus a constant, so one cursor
  // per row only moves forward.
  const int R = ring_;
  const int rows = (2 * R + 1) * (2 * R + 1);
  std::vector<size_t> cursor(rows, 0);
  BlockCandidates block;
  const size_t cells = cell_keys_.size();
  for (size_t c = 0; c < cells; ++c) {
    int64_t x, y, z;
    Unpack(cell_keys_[c], &x, &y, &z);
    block.x.clear(), block.y.clear(), block.z.clear(), block.index.clear();
    int row = 0;
    for (int64_t dz = -R; dz <= R; ++dz)
      for (int64_t dy = -R; dy <= R; ++dy, ++row) {
        const uint64_t lo = Pack(x - R, y + dy, z + dz), hi = Pack(x + R, y + dy, z + dz);
        size_t& a = cursor[row];
        while (a < cells && cell_keys_[a] < lo) ++a;
        size_t b = a;
        while (b < cells && cell_keys_[b] <= hi) ++b;
        const int first = cell_begin_[a], last = cell_begin_[b];
        block.x.insert(block.x.end(), xs_.begin() + first, xs_.begin() + last);
        block.y.insert(block.y.end(), ys_.begin() + first, ys_.begin() + last);
        block.z.insert(block.z.end(), zs_.begin() + first, zs_.begin() + last);
        block.index.insert(block.index.end(), order_.begin() + first, order_.begin() + last);
      }
    block.dist.resize(block.x.size());
    per_cell(static_cast<int>(c), block);
  }
}

// Squared distances from (px, py, pz) to every candidate of the block (a branch-free loop the
// compiler vectorises).
void NeighbourGrid::BlockDistances(float px, float py, float pz, BlockCandidates* block) {
  const size_t m = block->x.size();
  const float* cx = block->x.data();
  const float* cy = block->y.data();
  const float* cz = block->z.data();
  float* d = block->dist.data();
  for (size_t j = 0; j < m; ++j) {
    const float dx = px - cx[j], dy = py - cy[j], dz = pz - cz[j];
    d[j] = dx * dx + dy * dy + dz * dz;  // FLANN's L2_Simple order
  }
}

std::vector<double> NeighbourGrid::MeanKnnDistances(int k, Neighbourhoods* neighbourhoods) const {
  if (k < 1) throw std::invalid_argument("NeighbourGrid: k must be >= 1");
  const int n = static_cast<int>(order_.size());
  std::vector<double> mean(n, std::numeric_limits<double>::quiet_NaN());
  const bool want_knn = n >= k + 1;
  // Certified in the block: every candidate nearer than the block's boundary (margin >= ring·cell).
  // Those within ring·cell first (fewer to select from; they are also the neighbourhoods asked
  // for), all within the margin when they do not hold k others.
  const float r = static_cast<float>(ring_ * cell_);
  const float r2 = r * r;
  std::vector<float> within, d;
  SelectScratch scratch;
  std::vector<int> deferred;       // sorted positions the block could not certify
  std::vector<int> deferred_ring;  // and the ring to start their wider search at
  constexpr double kReachMargin = 1.05;
  Neighbourhoods* nb = neighbourhoods;
  size_t used = 0;
  if (nb != nullptr) {
    nb->begin.assign(n, 0);
    nb->end.assign(n, 0);
    // Memory kept by the caller from one cloud to the next; grows when needed (not zero-filled).
    const size_t guess = static_cast<size_t>(n) * 96;
    if (nb->index.size() < guess) nb->index.resize(guess), nb->sq.resize(guess);
  }
  SweepBlocks([&](int c, BlockCandidates& block) {
    const size_t m = block.x.size();
    if (within.size() < m) within.resize(m);
    for (int s = cell_begin_[c]; s < cell_begin_[c + 1]; ++s) {
      BlockDistances(xs_[s], ys_[s], zs_[s], &block);
      const float* dist = block.dist.data();
      // Branch-free compaction of the ones within r (itself included, at distance 0: the k
      // nearest others are the k + 1 nearest including the point itself, which adds nothing).
      float* out = within.data();
      size_t count = 0;
      if (nb != nullptr) {
        if (used + m > nb->index.size())
          nb->index.resize(2 * (used + m)), nb->sq.resize(2 * (used + m));
        int* out_i = nb->index.data() + used;
        out = nb->sq.data() + used;
        for (size_t j = 0; j < m; ++j) {
          out_i[count] = block.index[j];
          out[count] = dist[j];
          count += dist[j] <= r2;
        }
        nb->begin[order_[s]] = static_cast<int>(used);
        nb->end[order_[s]] = static_cast<int>(used + count);
        used += count;
      } else {
        for (size_t j = 0; j < m; ++j) {
          out[count] = dist[j];
          count += dist[j] <= r2;
        }
      }
      if (!want_knn) continue;
      if (static_cast<int>(count) >= k + 1) {
        mean[order_[s]] = SumSqrtOfKSmallest(out, static_cast<int>(count), k + 1, r2, &scratch) / k;
        continue;
      }
      const float margin = BlockMargin(Eigen::Vector3f(xs_[s], ys_[s], zs_[s]), ring_);
      const float m2 = margin * margin;
      out = within.data();
      count = 0;
      for (size_t j = 0; j < m; ++j) {
        out[count] = dist[j];
        count += dist[j] <= m2;
      }
      if (static_cast<int>(count) >= k + 1) {
        mean[order_[s]] = SumSqrtOfKSmallest(out, static_cast<int>(count), k + 1, m2, &scratch) / k;
        continue;
      }
      // Where to start the wider search: on a surface the count grows with the square of the
      // radius, so k + 1 points need about margin·sqrt((k + 1)/count) (5% more for luck); a
      // block of ring r certifies at least r cells. Starting too early only costs a ring more,
      // never the exact answer.
      const double reach =
          margin * std::sqrt((k + 1.0) / std::max<size_t>(count, 1)) * kReachMargin;
      deferred.push_back(s);
      deferred_ring.push_back(std::clamp(static_cast<int>(std::ceil(reach / cell_)), ring_ + 1,
                                         kLevelRings * kCoarsen));
    }
  });
  // The isolated points: wider blocks, ring by ring, then coarser grids.
  if (!deferred.empty()) {
    std::vector<double> m;
    MeanKnnOfPositions(deferred, k, ring_ + 1, &m, &deferred_ring);
    for (size_t w = 0; w < deferred.size(); ++w) mean[order_[deferred[w]]] = m[w];
  }
  return mean;
}

}  // namespace trailscope::ground_ransac
