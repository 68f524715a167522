// Exact neighbour queries on a voxel-downsampled cloud through a uniform grid of cubic cells
// (no PCL). Points are sorted by cell and processed cell by cell against the (2·ring + 1)³ block
// of cells around them, so a radius query with r <= ring·cell is always exact, and a k-nearest
// query is exact whenever k other points lie nearer than the block's boundary ("certified"). The
// points a block cannot certify are searched again with wider blocks, ring by ring, then on
// coarser grids, and the last few exhaustively. On voxel-grid output (at most one point per
// leaf) one pass does the neighbour work of the statistical outlier filter and of both normal
// estimations, several times faster than FLANN's kd-tree with the same answers.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace trailscope::ground_ransac {

// std::allocator whose value-less construct leaves the element default-initialised, so resize()
// does not zero-fill: the neighbour lists are written element by element right after.
template <typename T>
struct UninitialisedAllocator : std::allocator<T> {
  template <typename U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <typename U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <typename U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// Mean of the square roots of the k smallest of squared[0, n) (squared distances, every entry
// known to be <= `bound`, > 0), the statistical outlier filter's per-point statistic: a histogram
// of the entries over [0, bound] picks the bucket holding the k-th smallest, so only that bucket is
// ordered (the 41 smallest of ~64 in four linear passes, no nth_element). `scratch` is reused
// between calls. Throws std::invalid_argument unless 1 <= k <= n.
struct SelectScratch {
  std::vector<uint8_t> bucket;
  std::vector<float> pivot, below;
};
double MeanOfKSmallestBounded(const float* squared, int n, int k, float bound,
                              SelectScratch* scratch);

class NeighbourGrid {
 public:
  // Throws std::invalid_argument unless cell > 0 and 1 <= ring <= 8. Non-finite points must not
  // be passed, and the cloud must span fewer than 2^21 − 20 cells per axis (voxel-grid output
  // does: the voxel grid refuses more than 2^21 leaves, and a cell is larger than a leaf).
  // `ring`: the main pass looks at the (2·ring + 1)³ block of cells around a point's cell, so
  // radius queries are exact up to ring·cell. Smaller cells with a larger ring examine fewer
  // candidates (ring 2 with cell r/2: 15.6 r³ of volume instead of 27 r³).
  NeighbourGrid(const std::vector<Eigen::Vector3f>& points, double cell, int ring = 2);

  // Every point's neighbourhood within ring·cell, itself included (rows by point: the neighbours
  // of point i are index[begin[i] .. end[i]) with squared distances sq in the same range, in no
  // particular order; rows are laid out in the grid's order, not by i). index and sq are
  // longer than the rows need: their memory is meant to be kept by the caller from one cloud
  // to the next (not zero-filled on growth).
  struct Neighbourhoods {
    std::vector<int> begin, end;
    std::vector<int, UninitialisedAllocator<int>> index;
    std::vector<float, UninitialisedAllocator<float>> sq;
  };

  // Mean distance from every point to its k nearest other points (PCL's statistical outlier
  // statistic; exact, NaN only when the cloud has fewer than k + 1 points). The k nearest come
  // from the point's block (those within ring·cell, else all nearer than the block's boundary),
  // else from wider blocks ring by ring, else from coarser grids or all points. The same pass
  // fills `neighbourhoods` (optional) with every point's neighbours within ring·cell.
  std::vector<double> MeanKnnDistances(int k, Neighbourhoods* neighbourhoods = nullptr) const;

  // Mean k-nearest distance of the points `which` only, ring by ring from `first_ring` (<= 8;
  // exact).
  std::vector<double> MeanKnnDistancesOf(const std::vector<int>& which, int k,
                                         int first_ring = 1) const;

  double cell() const { return cell_; }

 private:
  // The candidates of one cell's block, contiguous (cache friendly), and scratch for distances.
  struct BlockCandidates {
    std::vector<float> x, y, z, dist;
    std::vector<int> index;
  };
  // per_cell(c, block) for every occupied cell c in key order, with the points of its
  // (2·ring + 1)³ block.
  template <typename PerCell>
  void SweepBlocks(PerCell per_cell) const;
  static void BlockDistances(float px, float py, float pz, BlockCandidates* block);
  // Sorted positions [first, last) of the points whose cells lie in the rows (y + dy, z + dz),
  // x − r .. x + r of the block of ring r around the cell `key`. `cursors` (one per row, kept
  // by the caller between calls) make a sweep over cells in key order cost a few steps per row.
  void BlockSpans(uint64_t key, int r, std::vector<std::pair<int, int>>* spans,
                  std::vector<size_t>* cursors) const;
  // Distance from p to the boundary of the (2·ring + 1)³ block around its cell.
  float BlockMargin(const Eigen::Vector3f& p, int ring) const;
  uint64_t KeyOf(const Eigen::Vector3f& p) const;
  // Exact mean k-nearest distances of the `count` points at sorted positions[0, count), all in one
  // cell, from blocks of rings first_ring .. 4 (one block per ring for all of them); NaN where even
  // the widest block cannot certify the answer, and then upper[w] = the (k + 1)-th smallest
  // distance to the points of that block (a bound on the true one) or infinity.
  void MeanKnnByRings(const int* positions, int count, int k, int first_ring, double* mean,
                      float* upper, std::vector<float>* d, SelectScratch* scratch,
                      std::vector<std::vector<size_t>>* ring_cursors) const;
  int CellOf(int s) const;  // the cell of sorted position s
  // Exact mean k-nearest distances of the points at sorted `positions`: rings up to 4, then (for
  // the few left) all points or (for many) the same on a grid of 4x wider cells, recursively.
  // NaN only when n < k + 1.
  // `first_rings` (optional, one per position): where to start each point's search instead.
  void MeanKnnOfPositions(const std::vector<int>& positions, int k, int first_ring,
                          std::vector<double>* mean,
                          const std::vector<int>* first_rings = nullptr) const;

  double cell_;
  int ring_ = 2;
  Eigen::Vector3d origin_;
  std::vector<int> order_;           // point indices sorted by cell key (sorted position → index)
  std::vector<float> xs_, ys_, zs_;  // coordinates in sorted order (contiguous candidates)
  std::vector<int> position_;        // index → sorted position
  std::vector<uint64_t> cell_keys_;  // sorted unique keys
  std::vector<int> cell_begin_;      // cell c = sorted positions [cell_begin_[c], cell_begin_[c+1])
};

}  // namespace trailscope::ground_ransac
