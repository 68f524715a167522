// Speed of the sparse SfM core at 640x480 (run on one core: `taskset -c 0`):
//  BM_Sequence           - the 150-frame synthetic corridor flight through SparseSfm::process;
//  counters:
//                          track_ms / track_fps (mean of non-keyframe frames: the per-frame path),
//                          kf_ms (mean of keyframe frames), ba_ms (bundle adjustment per keyframe),
//                          keyframes, points_per_kf.
//  BM_TrackingFrame      - one non-keyframe frame: pyramid + KLT + absolute pose, steady state.
//  BM_BundleAdjustment   - local BA alone on a synthetic window (6 keyframes, N points).
#include <benchmark/benchmark.h>

#include <ctime>
#include <opencv2/core/utility.hpp>
#include <random>

#include "synthetic_flight.h"
#include "trailscope/depth_sfm/bundle_adjustment.h"
#include "trailscope/depth_sfm/sparse_sfm.h"

namespace {

using namespace trailscope;
using namespace trailscope::depth_sfm;
namespace st = trailscope::depth_sfm::testing;

// CPU time of the calling thread: on a shared machine wall time includes other processes' turns.
double ThreadCpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

const std::vector<st::FlightFrame>& Flight() {
  static const auto f = st::RenderFlight(st::CorridorFlight(150));
  return f;
}

void BM_Sequence(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = Flight();
  const PinholeCamera K = st::IntrinsicsOf(st::Pinhole());
  double track_ms = 0, kf_ms = 0, ba_ms = 0, track_cpu = 0, kf_cpu = 0;
  int tracked = 0, kfs = 0, points = 0, snapshots = 0;
  for (auto _ : state) {
    SparseSfm sfm(SfmOptions(), K, 7);
    for (size_t i = 0; i < frames.size(); ++i) {
      const double c0 = ThreadCpuMs();
      const FrameResult r =
          sfm.Process(frames[i].grey, static_cast<int64_t>(i) * 33333333, static_cast<int>(i));
      const double cpu = ThreadCpuMs() - c0;
      if (r.is_new_keyframe) {
        kf_ms += r.timings.total_ms, ba_ms += r.timings.ba_ms, kf_cpu += cpu, ++kfs;
      } else if (r.state == TrackingState::kOk) {
        track_ms += r.timings.total_ms, track_cpu += cpu, ++tracked;
      }
      for (const KeyframeSnapshot& k : r.keyframes) points += k.points, ++snapshots;
    }
  }
  state.counters["track_ms"] = tracked ? track_ms / tracked : 0;
  state.counters["track_fps"] = tracked ? 1000.0 * tracked / track_ms : 0;
  state.counters["track_cpu_ms"] = tracked ? track_cpu / tracked : 0;
  state.counters["track_cpu_fps"] = tracked ? 1000.0 * tracked / track_cpu : 0;
  state.counters["kf_cpu_ms"] = kfs ? kf_cpu / kfs : 0;
  state.counters["kf_ms"] = kfs ? kf_ms / kfs : 0;
  state.counters["ba_ms"] = kfs ? ba_ms / kfs : 0;
  state.counters["keyframes"] = static_cast<double>(kfs) / state.iterations();
  state.counters["points_per_kf"] = snapshots ? static_cast<double>(points) / snapshots : 0;
}
BENCHMARK(BM_Sequence)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_TrackingFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto& frames = Flight();
  const PinholeCamera K = st::IntrinsicsOf(st::Pinhole());
  SfmOptions o;
  o.keyframes.max_frames_between = 0;
  // Replay frames 30..31 back and forth after warm-up: never enough parallax for a keyframe, so
  // every call is the tracking path.
  o.keyframes.min_tracked_points = 0;
  o.keyframes.min_tracked_ratio = 0;
  SparseSfm sfm(o, K, 7);
  for (int i = 0; i <= 30; ++i) sfm.Process(frames[i].grey, i * 33333333LL, i);
  int seq = 31, ok = 0, n = 0;
  for (auto _ : state) {
    const FrameResult r = sfm.Process(frames[30 + (seq & 1)].grey, seq * 33333333LL, seq);
    ++seq, ++n;
    ok += r.state == TrackingState::kOk && !r.is_new_keyframe;
  }
  state.counters["ok_fraction"] = static_cast<double>(ok) / n;
}
BENCHMARK(BM_TrackingFrame)->Unit(benchmark::kMillisecond);

void BM_BundleAdjustment(benchmark::State& state) {
  const PinholeCamera K{500, 500, 319.5, 239.5, 640, 480};  // the 640x480 test camera
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  BaProblem truth;
  for (int c = 0; c < 6; ++c) {
    BaCamera cam;
    cam.q_cam_world = Eigen::Quaterniond(Eigen::AngleAxisd(0.02 * c, Eigen::Vector3d::UnitY()));
    cam.t_cam_world = -(cam.q_cam_world * Eigen::Vector3d(0.1 * c, 0, 0.2 * c));
    cam.fixed = c == 0;
    truth.cameras.push_back(cam);
  }
  const int np = static_cast<int>(state.range(0));
  for (int p = 0; p < np; ++p) {
    const double z = 3 + 4 * u(rng);
    truth.points.push_back({Eigen::Vector3d((u(rng) - 0.5) * z, (u(rng) - 0.5) * 0.7 * z, z)});
    for (int c = 0; c < 6; ++c) {
      const Eigen::Vector3d Xc =
          truth.cameras[c].q_cam_world * truth.points.back().X_world + truth.cameras[c].t_cam_world;
      truth.observations.push_back({c, p, K.Project(Xc) + 0.5 * Eigen::Vector2d(g(rng), g(rng))});
    }
  }
  BaProblem noisy = truth;
  for (size_t c = 1; c < noisy.cameras.size(); ++c)
    noisy.cameras[c].t_cam_world += 0.01 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  for (BaPoint& p : noisy.points) p.X_world += 0.03 * Eigen::Vector3d(g(rng), g(rng), g(rng));
  double rmse = 0;
  for (auto _ : state) {
    BaProblem p = noisy;
    const BundleSummary s = BundleAdjust(&p, K, BundleOptions());
    rmse = s.final_rmse_px;
  }
  state.counters["final_rmse_px"] = rmse;
}
BENCHMARK(BM_BundleAdjustment)->Arg(500)->Arg(1000)->Arg(2000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
