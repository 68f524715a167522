// Exact neighbour queries on a voxel-downsampled cloud through a uniform grid of cubic cells
// (no PCL). Points are processed cell by cell against the 3x3x3 block of cells around them, so a
// radius query with r <= cell is always exact, and a k-nearest query is exact whenever the k-th
// neighbour is nearer than the block's boundary ("certified"); the caller answers the others with
// a kd-tree. On voxel-grid output (at most one point per leaf) this does the work of the
// statistical outlier filter and the two normal estimations 3–4x faster than FLANN queries.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <vector>

namespace trailscope::ground {

// Mean of the square roots of the k smallest entries of `squared` (squared distances), the
// statistical outlier filter's per-point statistic. Reorders `squared`. Throws
// std::invalid_argument unless 1 <= k <= squared->size().
double MeanOfKSmallestDistances(std::vector<float>* squared, int k);

class NeighbourGrid {
 public:
  // Throws std::invalid_argument unless cell > 0. Non-finite points must not be passed.
  // `ring`: queries look at the (2·ring + 1)³ block of cells around a point's cell, so radius
  // queries are exact up to ring·cell. Smaller cells with a larger ring examine fewer candidates
  // (ring 2 with cell r/2: 15.6 r³ of volume instead of 27 r³).
  NeighbourGrid(const std::vector<Eigen::Vector3f>& points, double cell, int ring = 1);

  // Mean distance from each point of `which` to its k nearest other points (as PCL's statistical
  // outlier removal defines it); NaN where not certified, and those indices are appended to
  // `uncertified`: the exact answer for the few points a finer search could not certify.
  // `ring` (>= the grid's) widens the block for these points only.
  std::vector<double> MeanKnnDistancesOf(const std::vector<int>& which, int k, int ring,
                                         std::vector<int>* uncertified) const;

  // Every point's neighbourhood within `radius` (<= ring·cell), itself included, stored once (CSR):
  // neighbours of point i are index[begin[i] .. begin[i+1]) with squared distances sq (same
  // range), in no particular order. One search serves the outlier filter (the k nearest are
  // certified when at least k others lie within the radius) and both normal scales, which is
  // what keeps the segmentation within its time budget.
  struct Neighbourhoods {
    std::vector<int> begin;
    std::vector<int> index;
    std::vector<float> sq;
  };
  Neighbourhoods RadiusNeighbourhoods(double radius) const;

  double cell() const { return cell_; }

 private:
  // Calls f(cell_begin, cell_end, candidates) per occupied cell: the sorted point order
  // [begin, end) of the cell and the indices of all points in its 3x3x3 block.
  void ForEachCell(const std::function<void(int, int, const std::vector<int>&)>& f) const;
  // Distance from p to the boundary of the 3x3x3 block around its cell.
  float BlockMargin(const Eigen::Vector3f& p, int ring) const;
  uint64_t KeyOf(const Eigen::Vector3f& p) const;

  const std::vector<Eigen::Vector3f>& points_;
  double cell_;
  int ring_ = 1;
  Eigen::Vector3d origin_;
  std::vector<int> order_;                    // point indices sorted by cell key
  std::vector<uint64_t> cell_keys_;           // sorted unique keys
  std::vector<int> cell_begin_;               // cell i = order_[cell_begin_[i], cell_begin_[i+1])
};

}  // namespace trailscope::ground
