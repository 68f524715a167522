// Cost of writing and reading frames.jsonl lines (strict syntax check + yaml-cpp + typed access).
#include <benchmark/benchmark.h>

#include <sstream>

#include "trailscope/records/frames_jsonl.h"

namespace {

using namespace trailscope;
using namespace trailscope::records;

FrameRecord Sample(int64_t seq) {
  FrameRecord f;
  f.seq = seq;
  f.t_ns = seq * 33333333;
  f.keyframe = seq % 30 == 0;
  f.tracking = TrackingState::kOk;
  f.pose = Sim3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1 * seq, -0.02, 1.5), 1.0);
  f.ground = GroundRecord{true, {Eigen::Vector3d(0.01, -0.99, -0.1), 1.2}, 0.1, 0.01, -20.5, 3, ""};
  f.trail = TrailRecord{true, {320.5, 400.25}, {300, 350, 40, 100}, -0.25, 0.93, 4000};
  f.validation = ValidationRecord{ValidationStatus::kOk, 0.9, 0.05};
  f.timings_ms = {{"source", 1.2}, {"depth_lsd", 31.5}, {"ground", 12.2}, {"detector", 4.5}};
  return f;
}

void BM_WriteFrameRecord(benchmark::State& state) {
  const FrameRecord f = Sample(42);
  for (auto _ : state) {
    std::ostringstream out;
    WriteFrameRecord(out, f);
    benchmark::DoNotOptimize(out.str().size());
  }
}
BENCHMARK(BM_WriteFrameRecord)->Unit(benchmark::kMicrosecond);

void BM_ReadFramesJsonl600(benchmark::State& state) {
  std::ostringstream out;
  for (int i = 0; i < 600; ++i) WriteFrameRecord(out, Sample(i));
  const std::string text = out.str();
  for (auto _ : state) {
    std::istringstream in(text);
    benchmark::DoNotOptimize(ParseFramesJsonl(in, "bench").size());
  }
}
BENCHMARK(BM_ReadFramesJsonl600)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
