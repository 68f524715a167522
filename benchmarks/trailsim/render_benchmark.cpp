// Speed of trailsim (issue 3: >= 20 frames/s at 640x480 on one core, including writing PNGs).
// Run on one core: taskset -c 0 build/tools/trailsim/benchmarks/trailsim_render_benchmark
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/sequence_writer.h"

namespace sim = trailscope::trailsim;

namespace {

const sim::World& world_for(const std::string& name) {
  static std::map<std::string, sim::World> worlds;  // benchmark-local cache, not library state
  auto it = worlds.find(name);
  if (it == worlds.end())
    it = worlds.emplace(name, sim::make_world(sim::scenario_by_name(name), 7, 500)).first;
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
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Render, curved, std::string("curved"))
    ->Arg(640)
    ->Arg(320)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Render, distractors, std::string("distractors"))
    ->Arg(640)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Render, slope, std::string("slope"))->Arg(640)->Unit(benchmark::kMillisecond);

// PNG encoding alone of one frame's four images (rgb, 16-bit depth, two masks): zlib level,
// strategy.
void BM_EncodePng(benchmark::State& state) {
  const sim::World& w = world_for("curved");
  const auto f = sim::Renderer(w, sim::camera_for_size(640, 480)).render(10);
  cv::Mat mm;
  f.depth_m.convertTo(mm, CV_16U, 1000.0);
  const std::vector<int> png = {cv::IMWRITE_PNG_COMPRESSION, static_cast<int>(state.range(0)),
                                cv::IMWRITE_PNG_STRATEGY, static_cast<int>(state.range(1))};
  std::vector<uchar> buf;
  size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const cv::Mat* m :
         std::vector<const cv::Mat*>{&f.bgr, &mm, &f.trail_mask, &f.obstacle_mask}) {
      cv::imencode(".png", *m, buf, png);
      bytes += buf.size();
    }
  }
  state.counters["kB"] = static_cast<double>(bytes) / 1024.0;
}
BENCHMARK(BM_EncodePng)
    ->Args({1, cv::IMWRITE_PNG_STRATEGY_DEFAULT})
    ->Args({1, cv::IMWRITE_PNG_STRATEGY_RLE})
    ->Args({1, cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY})
    ->Args({1, cv::IMWRITE_PNG_STRATEGY_FILTERED})
    ->Unit(benchmark::kMillisecond);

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
BENCHMARK(BM_WriteSequence)
    ->Args({25, 0})
    ->Args({25, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
