// Cost of ATE (association + Umeyama + errors) and RPE on a 600-pose flight.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "trailscope/eval/absolute_trajectory_error.h"
#include "trailscope/eval/relative_pose_error.h"

namespace {

using namespace trailscope::eval;
namespace records = trailscope::records;

void Flight(records::Trajectory* gt, records::Trajectory* est) {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int i = 0; i < 600; ++i) {
    records::StampedPose p;
    p.t_ns = std::llround(i * 1e9 / 30.0);
    p.position = Eigen::Vector3d(std::sin(i / 50.0), 0.1 * std::cos(i / 20.0), 0.05 * i);
    p.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(i / 100.0, Eigen::Vector3d::UnitY()));
    gt->push_back(p);
    p.position = 0.5 * p.position + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    p.t_ns += 3000000;
    est->push_back(p);
  }
}

void BM_Ate600(benchmark::State& state) {
  records::Trajectory gt, est;
  Flight(&gt, &est);
  for (auto _ : state) benchmark::DoNotOptimize(ComputeAte(est, gt).error.rmse);
}
BENCHMARK(BM_Ate600)->Unit(benchmark::kMicrosecond);

void BM_Rpe600(benchmark::State& state) {
  records::Trajectory gt, est;
  Flight(&gt, &est);
  for (auto _ : state) benchmark::DoNotOptimize(ComputeRpe(est, gt).translation.rmse);
}
BENCHMARK(BM_Rpe600)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
