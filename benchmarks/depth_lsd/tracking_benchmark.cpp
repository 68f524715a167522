// SE(3) tracking of a 640x480 frame against a keyframe (levels 4 → 1), and pyramid construction.
#include <benchmark/benchmark.h>

#include "bench_scene.h"
#include "trailscope/depth_lsd/direct_alignment.h"

namespace trailscope::depth_lsd::bench {
namespace {

void BM_BuildPyramid640(benchmark::State& state) {
  const Scene& s = GetScene();
  for (auto _ : state) benchmark::DoNotOptimize(BuildPyramid(s.v1.grey, s.K));
}
BENCHMARK(BM_BuildPyramid640)->Unit(benchmark::kMillisecond);

void BM_TrackSE3_640(benchmark::State& state) {
  const Scene& s = GetScene();
  int its = 0;
  for (auto _ : state) {
    const SE3AlignmentResult r =
        AlignSE3(*s.ref, s.p1, SE3(), s.o.tracker, s.o.stereo.camera_pixel_noise);
    if (!r.good) state.SkipWithError(r.reason.c_str());
    its = r.iterations[1] + r.iterations[2] + r.iterations[3] + r.iterations[4];
    benchmark::DoNotOptimize(r);
  }
  state.counters["points_l1"] = static_cast<double>(s.ref->points[1].size());
  state.counters["iterations"] = its;
}
BENCHMARK(BM_TrackSE3_640)->Unit(benchmark::kMillisecond);

// Pyramid + tracking: what one frame costs the tracker.
void BM_TrackFrame640(benchmark::State& state) {
  const Scene& s = GetScene();
  for (auto _ : state) {
    const ImagePyramid p = BuildPyramid(s.v1.grey, s.K);
    benchmark::DoNotOptimize(
        AlignSE3(*s.ref, p, SE3(), s.o.tracker, s.o.stereo.camera_pixel_noise));
  }
}
BENCHMARK(BM_TrackFrame640)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trailscope::depth_lsd::bench

BENCHMARK_MAIN();
