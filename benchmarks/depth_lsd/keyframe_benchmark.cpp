// New keyframe at 640x480: depth propagation, hole filling, regularisation, rescaling and the
// tracking reference (what LsdSlam::CreateKeyframe runs), plus one keyframe-to-keyframe Sim(3)
// constraint.
#include <benchmark/benchmark.h>

#include "bench_scene.h"
#include "trailscope/depth_lsd/direct_alignment.h"

namespace trailscope::depth_lsd::bench {
namespace {

void BM_CreateKeyframe640(benchmark::State& state) {
  const Scene& s = GetScene();
  const SE3 T = testing::Relative(s.T1, s.T0);
  for (auto _ : state) {
    PropagationStats ps;
    DepthMap d = DepthMap::Propagate(s.exact, s.p0.image[0], s.p1, T, &ps);
    d.FillHoles(s.p1);
    d.Regularize();
    d.ScaleIdepth(1.0 / d.MeanIdepth());
    benchmark::DoNotOptimize(BuildTrackingReference(1, s.K, s.p1, d, 1));
  }
}
BENCHMARK(BM_CreateKeyframe640)->Unit(benchmark::kMillisecond);

void BM_BuildTrackingReference640(benchmark::State& state) {
  const Scene& s = GetScene();
  for (auto _ : state) benchmark::DoNotOptimize(BuildTrackingReference(0, s.K, s.p0, s.exact, 1));
}
BENCHMARK(BM_BuildTrackingReference640)->Unit(benchmark::kMillisecond);

void BM_Sim3Constraint640(benchmark::State& state) {
  const Scene& s = GetScene();
  const SE3 T = testing::Relative(s.T1, s.T0);
  PropagationStats ps;
  DepthMap d = DepthMap::Propagate(s.exact, s.p0.image[0], s.p1, T, &ps);
  d.Regularize();
  const auto ref1 = BuildTrackingReference(1, s.K, s.p1, d, 1);
  const SE3 T01 = T.Inverse();
  for (auto _ : state)
    benchmark::DoNotOptimize(
        AlignSim3(*ref1, *s.ref, Sim3(T01), s.o.tracker, s.o.graph, s.o.stereo.camera_pixel_noise));
}
BENCHMARK(BM_Sim3Constraint640)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trailscope::depth_lsd::bench

BENCHMARK_MAIN();
