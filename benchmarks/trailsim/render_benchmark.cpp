// Speed of trailsim (issue 3: >= 20 frames/s at 640x480 on one core, including writing PNGs).
// Run on one core: taskset -c 0 build/tools/trailsim/benchmarks/trailsim_render_benchmark
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>

#include "trailscope/sim/image_effects.h"
#include "trailscope/sim/sequence_writer.h"

namespace sim = trailscope::sim;

namespace {

const sim::World& world_for(const std::string& name) {
  static std::map<std::string, sim::World> worlds;  // benchmark-local cache, not library state
  auto it = worlds.find(name);
  if (it == worlds.end()) it = worlds.emplace(name, sim::make_world(sim::scenario_by_name(name), 7, 500)).first;
  return it->second;
}

void BM_MakeWorld(benchmark::State& state) {
  const auto p = sim::scenario_by_name("curved");
  for (auto _ : state) benchmark::DoNotOptimize(sim::make_world(p, 7, 500));
}
BENCHMARK(BM_MakeWorld)->Unit(benchmark::kMillisecond);

void BM_Render(benchmark::State& state, const std::string& scenario) {
  const sim::World& w = world_for(scenario);
  const sim::Renderer r(w, sim::camera_for_size(static_cast<int>(state.range(0)),
                                                static_cast<int>(state.range(0)) * 3 / 4));
  int i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(r.render(i++ % 500));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Render, curved, std::string("curved"))->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Render, distractors, std::string("distractors"))->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Render, slope, std::string("slope"))->Arg(640)->Unit(benchmark::kMillisecond);

// Render + effects + PNG encoding and writing of all four images and the text files.
void BM_WriteSequence(benchmark::State& state) {
  const sim::World& w = world_for(state.range(1) ? "dark" : "curved");
  const auto cam = sim::camera_for_size(640, 480);
  const std::string dir = (std::filesystem::temp_directory_path() / "trailsim_bench_seq").string();
  const int frames = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const auto sum = sim::write_sequence(w, cam, frames, dir);
    if (!sum.ok()) state.SkipWithError(sum.reason.c_str());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations() * frames),
                                             benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_WriteSequence)->Args({25, 0})->Args({25, 1})->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
