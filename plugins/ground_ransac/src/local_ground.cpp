#include "trailscope/ground_ransac/local_ground.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace trailscope::ground_ransac {

bool LocalGroundOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(cell > 0.0) || !std::isfinite(cell)) return fail("local ground cell must be > 0");
  if (!(quantile >= 0.0 && quantile <= 1.0)) return fail("local ground quantile must be in [0, 1]");
  if (min_points < 1) return fail("local ground min_points must be >= 1");
  if (!(max_offset >= 0.0) || !std::isfinite(max_offset))
    return fail("local ground max_offset must be >= 0");
  return true;
}

namespace {

// Two cell coordinates in one key; cells beyond ±2³⁰ (points 10⁸ cells away) cannot occur for
// finite clouds in segmenter units, and are clamped.
int64_t CellKey(int64_t a, int64_t b) {
  constexpr int64_t kLimit = int64_t{1} << 30;
  a = std::clamp(a, -kLimit, kLimit - 1) + kLimit;
  b = std::clamp(b, -kLimit, kLimit - 1) + kLimit;
  return (a << 31) | b;
}

}  // namespace

std::vector<float> LocalGroundHeights(const std::vector<Eigen::Vector3f>& points,
                                      const std::vector<float>& heights, const GroundPlane& plane,
                                      const LocalGroundOptions& options) {
  const size_t n = points.size();
  std::vector<float> reference(n, 0.0f);
  if (n == 0) return reference;
  // Two axes on the plane: the camera's forward axis and the right-hand one, both projected.
  const Eigen::Vector3d up = plane.n.normalized();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitZ() - up * up.z();
  if (forward.norm() < 1e-6) forward = Eigen::Vector3d::UnitX() - up * up.x();
  forward.normalize();
  const Eigen::Vector3d side = up.cross(forward);

  // Each point's cell (coordinates and key), and the heights of each cell.
  const double inv_cell = 1.0 / options.cell;
  std::vector<int64_t> ca(n), cb(n), key(n);
  std::unordered_map<int64_t, std::vector<float>> cell_heights;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    ca[i] = static_cast<int64_t>(std::floor(forward.dot(p) * inv_cell));
    cb[i] = static_cast<int64_t>(std::floor(side.dot(p) * inv_cell));
    key[i] = CellKey(ca[i], cb[i]);
    cell_heights[key[i]].push_back(heights[i]);
  }

  // One reference per occupied cell, from the heights of its 3x3 neighbourhood.
  std::unordered_map<int64_t, float> cell_reference;
  cell_reference.reserve(cell_heights.size());
  std::vector<float> pooled;
  const float max_offset = static_cast<float>(options.max_offset);
  for (size_t i = 0; i < n; ++i) {
    if (cell_reference.count(key[i])) continue;
    pooled.clear();
    for (int64_t da = -1; da <= 1; ++da)
      for (int64_t db = -1; db <= 1; ++db) {
        auto it = cell_heights.find(CellKey(ca[i] + da, cb[i] + db));
        if (it != cell_heights.end())
          pooled.insert(pooled.end(), it->second.begin(), it->second.end());
      }
    float ref = 0.0f;
    if (static_cast<int>(pooled.size()) >= options.min_points) {
      const size_t k = std::min(pooled.size() - 1,
                                static_cast<size_t>(options.quantile * (pooled.size() - 1) + 0.5));
      std::nth_element(pooled.begin(), pooled.begin() + k, pooled.end());
      ref = std::clamp(pooled[k], 0.0f, max_offset);
    }
    cell_reference.emplace(key[i], ref);
  }
  for (size_t i = 0; i < n; ++i) reference[i] = cell_reference.at(key[i]);
  return reference;
}

}  // namespace trailscope::ground_ransac
