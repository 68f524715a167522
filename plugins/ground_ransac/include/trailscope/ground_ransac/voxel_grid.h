// Voxel-grid downsampling: every occupied cubic leaf is replaced by the centroid of its points
// (the semantics of pcl::VoxelGrid). Own implementation, because pcl::VoxelGrid packs voxel indices
// into 32 bits and refuses (returning the input unchanged) once extent/leaf exceeds that — which
// the far, sparse points of a monocular map do at the paper's leaf of 0.02 — and because a radix
// sort on 64-bit keys keeps the ~10⁶ points of 10 accumulated keyframes inside the time budget.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace trailscope::ground_ransac {

struct VoxelGridResult {
  std::vector<Eigen::Vector3f> centroids;  // ordered by voxel key (deterministic)
  // For each input point, the index of its centroid (or -1 for a non-finite point). Empty unless
  // requested.
  std::vector<int32_t> point_to_voxel;
  std::vector<double> weights;  // points (or summed input weights) behind each centroid
  bool ok = true;  // false only when the extent exceeds 2^21 leaves on an axis (see reason)
  const char* reason = "";
};

// Working memory of the downsampling (keys and their radix sort), kept between calls by a caller
// that grids a cloud per keyframe: fresh buffers of this size cost more in page faults than the
// sort itself.
struct VoxelGridScratch {
  std::vector<uint64_t> keys, keys_tmp;
  std::vector<uint32_t> index, index_tmp;
};

// Throws std::invalid_argument unless leaf > 0 and finite. Non-finite points are skipped.
// `scratch` (optional) is reused working memory.
VoxelGridResult VoxelGridDownsample(const std::vector<Eigen::Vector3f>& points, double leaf,
                                    bool want_point_to_voxel = false,
                                    VoxelGridScratch* scratch = nullptr);
// The same with a weight per point (weighted centroids; `weights` as long as `points`, > 0).
// Re-gridding a voxel grid's centroids with their weights at a larger leaf gives each coarse
// voxel the weighted mean of the fine centroids it contains: the point-budget step of the
// segmenter uses it instead of a second pass over the ~10⁶ raw points.
VoxelGridResult VoxelGridDownsampleWeighted(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<double>& weights, double leaf,
                                            VoxelGridScratch* scratch = nullptr);

}  // namespace trailscope::ground_ransac
