// Depth update of a 640x480 keyframe from one new frame: epipolar stereo + EKF + regularisation,
// for a converged keyframe (narrow ±2σ searches) and for an empty one (full-range searches).
#include <benchmark/benchmark.h>

#include "bench_scene.h"

namespace trailscope::depth_lsd::bench {
namespace {

void BM_DepthUpdateConverged640(benchmark::State& state) {
  const Scene& s = GetScene();
  const SE3 T = testing::Relative(s.T1, s.T0);
  StereoStats st;
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap d = s.exact;
    state.ResumeTiming();
    st = d.Update(s.p0, s.p1, T);
    d.Regularize();
    benchmark::DoNotOptimize(d);
  }
  state.counters["candidates"] = st.candidates;
  state.counters["fused"] = st.fused;
}
BENCHMARK(BM_DepthUpdateConverged640)->Unit(benchmark::kMillisecond);

// What LsdSlam::Map runs per tracked frame on the active keyframe: stereo + EKF, hole filling,
// regularisation and the new tracking reference (the keyframe's depth map is ready after this).
void BM_DepthUpdateFull640(benchmark::State& state) {
  const Scene& s = GetScene();
  const SE3 T = testing::Relative(s.T1, s.T0);
  int filled = 0;
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap d = s.exact;
    state.ResumeTiming();
    d.Update(s.p0, s.p1, T);
    filled = d.FillHoles(s.p0);
    d.Regularize();
    benchmark::DoNotOptimize(BuildTrackingReference(0, s.K, s.p0, d, 1));
  }
  state.counters["filled"] = filled;
}
BENCHMARK(BM_DepthUpdateFull640)->Unit(benchmark::kMillisecond);

void BM_FillHoles640(benchmark::State& state) {
  const Scene& s = GetScene();
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap d = s.exact;
    state.ResumeTiming();
    benchmark::DoNotOptimize(d.FillHoles(s.p0));
  }
}
BENCHMARK(BM_FillHoles640)->Unit(benchmark::kMillisecond);

void BM_DepthUpdateEmpty640(benchmark::State& state) {
  const Scene& s = GetScene();
  const SE3 T = testing::Relative(s.T1, s.T0);
  StereoStats st;
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap d(s.K, s.o);
    d.SetKeyframeImage(s.p0);
    state.ResumeTiming();
    st = d.Update(s.p0, s.p1, T);
    d.Regularize();
    benchmark::DoNotOptimize(d);
  }
  state.counters["created"] = st.created;
}
BENCHMARK(BM_DepthUpdateEmpty640)->Unit(benchmark::kMillisecond);

void BM_StereoOnlyConverged640(benchmark::State& state) {
  const Scene& s = GetScene();
  const SE3 T = testing::Relative(s.T1, s.T0);
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap d = s.exact;
    state.ResumeTiming();
    benchmark::DoNotOptimize(d.Update(s.p0, s.p1, T));
  }
}
BENCHMARK(BM_StereoOnlyConverged640)->Unit(benchmark::kMillisecond);

void BM_Regularize640(benchmark::State& state) {
  const Scene& s = GetScene();
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap d = s.exact;
    state.ResumeTiming();
    benchmark::DoNotOptimize(d.Regularize());
  }
}
BENCHMARK(BM_Regularize640)->Unit(benchmark::kMillisecond);

// A trailsim-like sparse map: every 10th hypothesis of the exact map (~7% of the pixels valid).
void BM_RegularizeSparse640(benchmark::State& state) {
  const Scene& s = GetScene();
  DepthMap sparse = s.exact;
  auto& h = sparse.mutable_hypotheses();
  for (size_t i = 0; i < h.size(); ++i)
    if (i % 10 != 0) h[i].valid = false;
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap d = sparse;
    state.ResumeTiming();
    benchmark::DoNotOptimize(d.Regularize());
  }
}
BENCHMARK(BM_RegularizeSparse640)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace trailscope::depth_lsd::bench

BENCHMARK_MAIN();
