// source_video's cost per frame from a PNG folder (issue 16: <= 2 ms per frame on one core): what
// main read with (cv::imread, then the grey conversion every frame gets) beside the sequence reader
// source_video uses now (one file read, the PNG decoder of png_decoder.h), on trailsim frames
// written as trailsim writes them (640x480, zlib level 1).
// Run: taskset -c 0 build/benchmarks/framework/source_video_benchmark
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../../framework/src/builtin/frame_sequence.h"
#include "trailscope/records/sequence_layout.h"
#include "trailscope/trailsim/sequence_writer.h"

namespace {

constexpr int kFrames = 30;

// A trailsim flight in a temporary folder, written once per process.
const std::string& flight_dir() {
  static const std::string dir = [] {
    const std::string d =
        (std::filesystem::temp_directory_path() / "trailscope_source_video_benchmark").string();
    std::filesystem::remove_all(d);
    namespace sim = trailscope::trailsim;
    const sim::World world = sim::make_world(sim::scenario_by_name("curved"), 1, kFrames);
    const sim::WriteSummary s =
        sim::write_sequence(world, sim::camera_for_size(640, 480), kFrames, d);
    if (!s.ok()) throw std::runtime_error(s.reason);
    return d;
  }();
  return dir;
}

// main's read: cv::imread of the file, then the grey image.
void BM_PngFrameOpenCvImread(benchmark::State& state) {
  const std::string dir = flight_dir() + "/rgb/";
  int i = 0;
  for (auto _ : state) {
    cv::Mat bgr = cv::imread(dir + trailscope::records::SequenceFrameName(i++ % kFrames),
                             cv::IMREAD_UNCHANGED);
    cv::Mat grey;
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    benchmark::DoNotOptimize(grey.data);
  }
}
BENCHMARK(BM_PngFrameOpenCvImread)->Unit(benchmark::kMillisecond);

// source_video's read now: the trailsim sequence reader, then the grey image.
void BM_PngFrameSequenceReader(benchmark::State& state) {
  trailscope::host::SequenceRequest request;
  request.path = flight_dir();
  std::string error;
  auto seq = trailscope::builtin::open_sequence(request, "trailsim", 50, &error);
  if (!seq) {
    state.SkipWithError(error.c_str());
    return;
  }
  int i = 0;
  cv::Mat bgr, grey;
  int64_t t_ns = 0;
  for (auto _ : state) {
    if (!seq->read(i++ % kFrames, &bgr, &t_ns, &error)) state.SkipWithError(error.c_str());
    cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
    benchmark::DoNotOptimize(grey.data);
  }
}
BENCHMARK(BM_PngFrameSequenceReader)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
