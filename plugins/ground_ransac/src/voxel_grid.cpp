#include "trailscope/ground_ransac/voxel_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace trailscope::ground_ransac {
namespace {

constexpr int kBitsPerAxis = 21;  // 3 x 21 bits fit a 64-bit key
constexpr int kRadixBits = 11;    // 2048 buckets per pass: cache friendly

// Stable LSD radix sort of (key, index) by key, over the lowest `bits` bits.
void RadixSort(std::vector<uint64_t>* keys, std::vector<uint32_t>* index, int bits,
               std::vector<uint64_t>* keys_tmp_buffer, std::vector<uint32_t>* index_tmp_buffer) {
  const size_t n = keys->size();
  std::vector<uint64_t>& keys_tmp = *keys_tmp_buffer;
  std::vector<uint32_t>& index_tmp = *index_tmp_buffer;
  keys_tmp.resize(n);
  index_tmp.resize(n);
  std::vector<uint32_t> count(1u << kRadixBits);
  for (int shift = 0; shift < bits; shift += kRadixBits) {
    std::fill(count.begin(), count.end(), 0u);
    const uint64_t mask = (1u << kRadixBits) - 1;
    for (size_t i = 0; i < n; ++i) ++count[((*keys)[i] >> shift) & mask];
    uint32_t sum = 0;
    for (uint32_t& c : count) {
      const uint32_t c0 = c;
      c = sum;
      sum += c0;
    }
    for (size_t i = 0; i < n; ++i) {
      const uint32_t dst = count[((*keys)[i] >> shift) & mask]++;
      keys_tmp[dst] = (*keys)[i];
      index_tmp[dst] = (*index)[i];
    }
    keys->swap(keys_tmp);
    index->swap(index_tmp);
  }
}

int BitsFor(uint64_t max_value) {
  int bits = 1;
  while (bits < 64 && (max_value >> bits) != 0) ++bits;
  return bits;
}

}  // namespace

static VoxelGridResult Downsample(const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<double>* weights, double leaf,
                                  bool want_point_to_voxel, VoxelGridScratch* scratch) {
  VoxelGridScratch local;
  if (scratch == nullptr) scratch = &local;
  if (!(leaf > 0.0) || !std::isfinite(leaf))
    throw std::invalid_argument("VoxelGridDownsample: leaf must be > 0 and finite");
  VoxelGridResult result;
  if (want_point_to_voxel) result.point_to_voxel.assign(points.size(), -1);

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  size_t finite = 0;
  for (const Eigen::Vector3f& p : points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
    ++finite;
  }
  if (finite == 0) return result;
  const double inv_leaf = 1.0 / leaf;
  Eigen::Matrix<int64_t, 3, 1> cells;
  for (int a = 0; a < 3; ++a) {
    cells[a] = static_cast<int64_t>(std::floor((hi[a] - lo[a]) * inv_leaf)) + 1;
    if (cells[a] > (int64_t{1} << kBitsPerAxis)) {
      result.ok = false;
      result.reason = "voxel grid: cloud extent exceeds 2^21 leaves on an axis";
      return result;
    }
  }
  std::vector<uint64_t>& keys = scratch->keys;
  std::vector<uint32_t>& index = scratch->index;
  keys.clear();
  index.clear();
  keys.reserve(finite);
  index.reserve(finite);
  const uint64_t sy = static_cast<uint64_t>(cells[0]);
  const uint64_t sz = sy * static_cast<uint64_t>(cells[1]);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f& p = points[i];
    if (!p.allFinite()) continue;
    uint64_t c[3];
    for (int a = 0; a < 3; ++a) {
      int64_t k = static_cast<int64_t>(std::floor((p[a] - lo[a]) * inv_leaf));
      c[a] = static_cast<uint64_t>(std::min<int64_t>(std::max<int64_t>(k, 0), cells[a] - 1));
    }
    keys.push_back(c[0] + c[1] * sy + c[2] * sz);
    index.push_back(static_cast<uint32_t>(i));
  }
  RadixSort(&keys, &index, BitsFor(sz * static_cast<uint64_t>(cells[2]) - 1), &scratch->keys_tmp,
            &scratch->index_tmp);

  for (size_t begin = 0; begin < keys.size();) {
    size_t end = begin;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0.0;
    while (end < keys.size() && keys[end] == keys[begin]) {
      const double w = weights ? (*weights)[index[end]] : 1.0;
      sum += w * points[index[end]].cast<double>();
      weight += w;
      ++end;
    }
    const int32_t voxel = static_cast<int32_t>(result.centroids.size());
    result.centroids.push_back((sum / weight).cast<float>());
    result.weights.push_back(weight);
    if (want_point_to_voxel)
      for (size_t j = begin; j < end; ++j) result.point_to_voxel[index[j]] = voxel;
    begin = end;
  }
  return result;
}

VoxelGridResult VoxelGridDownsample(const std::vector<Eigen::Vector3f>& points, double leaf,
                                    bool want_point_to_voxel, VoxelGridScratch* scratch) {
  return Downsample(points, nullptr, leaf, want_point_to_voxel, scratch);
}

VoxelGridResult VoxelGridDownsampleWeighted(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<double>& weights, double leaf,
                                            VoxelGridScratch* scratch) {
  if (weights.size() != points.size())
    throw std::invalid_argument("VoxelGridDownsampleWeighted: one weight per point");
  for (double w : weights)
    if (!(w > 0.0) || !std::isfinite(w))
      throw std::invalid_argument("VoxelGridDownsampleWeighted: weights must be > 0");
  return Downsample(points, &weights, leaf, false, scratch);
}

}  // namespace trailscope::ground_ransac
