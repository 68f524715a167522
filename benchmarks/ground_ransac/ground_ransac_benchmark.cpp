// Speed of ground_ransac's core (algorithms.md targets: ≤ 50 ms per keyframe with 10 accumulated
// 640x480 semi-dense keyframes on one core; ≤ 2 ms per-frame re-projection).
// Run: taskset -c 0 ./ground_ransac_benchmark
#include <benchmark/benchmark.h>

#include <vector>

#include "../../tests/plugins/ground_ransac/synthetic_scene.h"
#include "trailscope/ground_ransac/ground_ransac.h"
#include "trailscope/ground_ransac/voxel_grid.h"

namespace trailscope::ground_ransac {
namespace {

constexpr double kDeg = M_PI / 180.0;

Similarity3 FlightPose(double y) {
  return testing::CameraPose({0.2 * std::sin(y), y, 1.5}, 10 * kDeg, 2 * kDeg, 0.03 * y);
}

// 11 semi-dense keyframes (~25% of the pixels, 0.3% depth noise) along a flight; rendered once.
const std::vector<KeyframeView>& Keyframes() {
  static const std::vector<KeyframeView> keyframes = [] {
    std::vector<KeyframeView> out;
    const testing::Scene scene = testing::ForestScene();
    for (int k = 0; k < 11; ++k) {
      testing::RenderOptions ro;
      ro.density = DepthDensity::kSemiDense;
      ro.coverage = 0.25;
      ro.relative_noise = 0.003;
      ro.seed = 1 + k;
      out.push_back(
          testing::RenderKeyframe(scene, FlightPose(0.4 * k), testing::Camera640(), ro, k).view);
    }
    return out;
  }();
  return keyframes;
}

// One keyframe processed with 10 keyframes accumulated (the 11th re-sent as a new revision each
// iteration, so the union always holds 10 keyframes).
// Args: neighbour search (0 grid = default, 1 PCL kd-tree), point budget after the voxel grid.
void BM_ProcessKeyframeWith10Accumulated(benchmark::State& state) {
  const auto& kfs = Keyframes();
  GroundRansacOptions options;
  options.segmenter.neighbour_search =
      state.range(0) == 0 ? NeighbourSearch::kGrid : NeighbourSearch::kKdTree;
  options.segmenter.max_points_after_voxel = static_cast<int>(state.range(1));
  GroundRansac ground(options, 1);
  for (int k = 0; k < 10; ++k) ground.ProcessKeyframe(kfs[k]);
  KeyframeView current = kfs[10];
  StageTimings sum;
  int accumulated = 0, after_voxel = 0, after_outliers = 0, candidates = 0;
  int64_t n = 0;
  for (auto _ : state) {
    ++current.revision;
    const GroundResult r = ground.ProcessKeyframe(current);
    if (!r.valid) state.SkipWithError(r.reason.c_str());
    sum.backproject_ms += r.timings.backproject_ms;
    sum.accumulate_ms += r.timings.accumulate_ms;
    sum.segmentation.voxel_ms += r.timings.segmentation.voxel_ms;
    sum.segmentation.outliers_ms += r.timings.segmentation.outliers_ms;
    sum.segmentation.normals_ms += r.timings.segmentation.normals_ms;
    sum.segmentation.plane_ms += r.timings.segmentation.plane_ms;
    sum.segmentation.classify_ms += r.timings.segmentation.classify_ms;
    sum.segmentation.total_ms += r.timings.segmentation.total_ms;
    sum.mask_ms += r.timings.mask_ms;
    sum.total_ms += r.timings.total_ms;
    accumulated = r.accumulated_points;
    after_voxel = r.segmentation.after_voxel;
    after_outliers = r.segmentation.after_outliers;
    candidates = r.segmentation.ground_candidates;
    ++n;
  }
  const double k = n > 0 ? 1.0 / n : 0.0;
  state.counters["backproject_ms"] = sum.backproject_ms * k;
  state.counters["accumulate_ms"] = sum.accumulate_ms * k;
  state.counters["voxel_ms"] = sum.segmentation.voxel_ms * k;
  state.counters["outliers_ms"] = sum.segmentation.outliers_ms * k;
  state.counters["normals_don_ms"] = sum.segmentation.normals_ms * k;
  state.counters["ransac_ms"] = sum.segmentation.plane_ms * k;
  state.counters["classify_ms"] = sum.segmentation.classify_ms * k;
  state.counters["segment_total_ms"] = sum.segmentation.total_ms * k;
  state.counters["mask_ms"] = sum.mask_ms * k;
  state.counters["total_cpu_ms"] = sum.total_ms * k;
  state.counters["points_union"] = accumulated;
  state.counters["points_voxel"] = after_voxel;
  state.counters["points_sor"] = after_outliers;
  state.counters["candidates"] = candidates;
}
BENCHMARK(BM_ProcessKeyframeWith10Accumulated)
    ->ArgNames({"kdtree", "budget"})
    ->Args({0, 30000})
    ->Args({1, 30000})
    ->Args({0, 15000})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

// The voxel grid alone on the 10-keyframe union (a yardstick of how loaded the machine is: it is
// one radix sort and one pass).
void BM_VoxelGridOnUnion(benchmark::State& state) {
  const auto& kfs = Keyframes();
  KeyframeAccumulator acc(AccumulatorOptions{});
  for (int k = 0; k < 10; ++k)
    acc.Insert(k, 0, kfs[k].T_world_cam, BackProjectKeyframe(kfs[k], BackProjectionOptions{}));
  const auto cloud = acc.UnionInCamera(kfs[9].T_world_cam);
  for (auto _ : state) {
    const VoxelGridResult r = VoxelGridDownsample(cloud, 0.02 * 8.0);
    benchmark::DoNotOptimize(r.centroids.data());
  }
  state.counters["points"] = cloud.size();
}
BENCHMARK(BM_VoxelGridOnUnion)->Unit(benchmark::kMillisecond);

// Per-frame re-projection of the latest obstacles into a tracked frame.
void BM_ReprojectForFrame(benchmark::State& state) {
  const auto& kfs = Keyframes();
  GroundRansac ground(GroundRansacOptions{}, 1);
  GroundResult last;
  for (int k = 0; k < 11; ++k) last = ground.ProcessKeyframe(kfs[k]);
  const Similarity3 T = FlightPose(0.4 * 10 + 0.1);
  int points = 0;
  double ms_sum = 0.0;
  int64_t n = 0;
  for (auto _ : state) {
    const FrameMaskResult f = ground.ReprojectForFrame(T, testing::Camera640());
    benchmark::DoNotOptimize(f.mask.detector.data);
    points = f.points;
    ms_sum += f.ms;
    ++n;
  }
  state.counters["obstacle_points"] = points;
  state.counters["cpu_ms"] = ms_sum / std::max<int64_t>(1, n);
}
BENCHMARK(BM_ReprojectForFrame)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trailscope::ground_ransac

BENCHMARK_MAIN();
