// Cost of scoring one 640×480 frame by the trail-success rule (disc dilation of radius 13 px,
// inside fraction, principal axes), and of the evaluator that also scores the baseline.
#include <benchmark/benchmark.h>

#include <cmath>

#include "trailscope/eval/trail_success.h"
#include "trailscope/eval/trail_success_evaluator.h"

namespace {

using trailscope::eval::ScoreTrailFrame;
using trailscope::eval::TrailSuccessEvaluator;

// A curved trail band and an elongated hypothesis on it.
void Fixture(cv::Mat* gt, cv::Mat* h) {
  *gt = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0));
  *h = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < 480; ++v) {
    const int c = 320 + static_cast<int>(80 * std::sin(v / 120.0));
    const int half = 20 + v / 8;
    for (int u = std::max(0, c - half); u < std::min(640, c + half); ++u) gt->at<uchar>(v, u) = 255;
    if (v > 200)
      for (int u = c - 15; u < c + 15; ++u) h->at<uchar>(v, u) = 255;
  }
}

void BM_ScoreTrailFrame(benchmark::State& state) {
  cv::Mat gt, h;
  Fixture(&gt, &h);
  for (auto _ : state) benchmark::DoNotOptimize(ScoreTrailFrame(h, gt).hit);
}
BENCHMARK(BM_ScoreTrailFrame)->Unit(benchmark::kMicrosecond);

void BM_EvaluatorWithBaseline(benchmark::State& state) {
  cv::Mat gt, h;
  Fixture(&gt, &h);
  TrailSuccessEvaluator eval;
  int64_t seq = 0;
  for (auto _ : state) benchmark::DoNotOptimize(eval.Process(seq++, true, h, gt).baseline.hit);
}
BENCHMARK(BM_EvaluatorWithBaseline)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
