// The whole LsdSlam::Process() per frame at 640x480 over a 30-frame corridor flight (two-view
// initialisation, keyframes, graph), with per-stage means from the result timings as counters;
// and the same flight's two halves apart (what a realtime run's tracking and mapping threads each
// spend), in thread CPU time.
#include <benchmark/benchmark.h>
#include <time.h>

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

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

// Track() and Map() called in turn (the inline order, so the map is the replay one); counters:
// thread CPU ms per tracked frame (after the start), per depth update and per new keyframe.
void BM_TrackAndMapHalves640(benchmark::State& state) {
  ts::PinholeK k;
  const auto& frames = Frames(&k);
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  double track = 0, map_update = 0, map_kf = 0;
  int n = 0, n_track = 0, n_update = 0, n_kf = 0;
  for (auto _ : state) {
    state.PauseTiming();
    LsdSlam slam(o, testing::ToIntrinsics(k), 1);
    state.ResumeTiming();
    for (size_t i = 0; i < frames.size(); ++i) {
      const double t0 = ThreadCpuMs();
      TrackResult r = slam.Track(frames[i], static_cast<int64_t>(i), static_cast<int>(i));
      const double t1 = ThreadCpuMs();
      const bool tracked = r.state == TrackingState::kOk && r.changed_keyframes.empty();
      slam.Map(&r);
      const double t2 = ThreadCpuMs();
      ++n;
      // Tracking proper: the frames of the two-view start (stereo on candidate motions) apart.
      if (tracked) track += t1 - t0, ++n_track;
      if (r.timings.keyframe_ms > 0) {
        map_kf += t2 - t1, ++n_kf;
      } else if (r.timings.depth_update_ms > 0) {
        map_update += t2 - t1, ++n_update;
      }
    }
  }
  state.SetItemsProcessed(n);
  state.counters["track_cpu_ms"] = n_track > 0 ? track / n_track : 0;
  state.counters["tracked_frames"] = n_track / static_cast<double>(state.iterations());
  state.counters["depth_update_cpu_ms"] = n_update > 0 ? map_update / n_update : 0;
  state.counters["keyframe_cpu_ms"] = n_kf > 0 ? map_kf / n_kf : 0;
}
BENCHMARK(BM_TrackAndMapHalves640)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace trailscope::depth_lsd::bench

BENCHMARK_MAIN();
