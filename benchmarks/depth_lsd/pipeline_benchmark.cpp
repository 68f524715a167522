// The whole LsdSlam::Process() per frame at 640x480 over a 30-frame corridor flight (two-view
// initialisation, keyframes, graph), with per-stage means from the result timings as counters.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "synthetic_sequence.h"
#include "trailscope/depth_lsd/lsd_slam.h"

namespace trailscope::depth_lsd::bench {
namespace {

const std::vector<cv::Mat>& Frames(ts::PinholeK* k) {
  static std::vector<cv::Mat> frames;
  static ts::PinholeK kk = testing::MakeK(640, 480);
  if (frames.empty()) {
    const auto scene = ts::make_corridor_scene(7, 1024);
    for (const auto& T : testing::CorridorFlight(30, 0.6))
      frames.push_back(ts::render_rects(scene, kk, T).grey);
  }
  *k = kk;
  return frames;
}

void BM_Process640PerFrame(benchmark::State& state) {
  ts::PinholeK k;
  const auto& frames = Frames(&k);
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  StageTimings sum;
  int n = 0, kfs = 0, lost = 0;
  for (auto _ : state) {
    state.PauseTiming();
    LsdSlam slam(o, testing::ToIntrinsics(k), 1);
    state.ResumeTiming();
    for (size_t i = 0; i < frames.size(); ++i) {
      const TrackResult r = slam.Process(frames[i], static_cast<int64_t>(i), static_cast<int>(i));
      sum.tracking_ms += r.timings.tracking_ms, sum.depth_update_ms += r.timings.depth_update_ms;
      sum.keyframe_ms += r.timings.keyframe_ms, sum.graph_ms += r.timings.graph_ms;
      sum.total_ms += r.timings.total_ms;
      kfs += r.is_new_keyframe;
      lost += r.state == TrackingState::kLost;
      ++n;
    }
  }
  state.SetItemsProcessed(n);
  state.counters["tracking_ms"] = sum.tracking_ms / n;
  state.counters["depth_ms"] = sum.depth_update_ms / n;
  state.counters["keyframe_ms_per_kf"] = kfs > 0 ? sum.keyframe_ms / kfs : 0;
  state.counters["total_ms"] = sum.total_ms / n;
  state.counters["lost"] = lost;
}
BENCHMARK(BM_Process640PerFrame)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace trailscope::depth_lsd::bench

BENCHMARK_MAIN();
