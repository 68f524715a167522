// sink_run's cost per frame (issue 16: <= 2 ms per frame on one core), on trailsim frames (640x480)
// with a detector estimate (80x60 region and obstacle mask), a validation and a pose a frame: one
// iteration is a whole run of kFrames frames (configure, process() each frame, finish()).
//   caller_ms_per_frame: CPU of the thread that calls process() (what the graph waits for);
//   the benchmark's CPU column with /process_cpu: every thread of the process, the writer too.
// Run: taskset -c 0 build/framework/benchmarks/sink_run_benchmark
// The same binary against another build's sink: LD_LIBRARY_PATH=<that build's framework dir>.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <time.h>
#include <trailscope/host/registry.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "../../framework/src/builtin/builtins.h"
#include "trailscope/records/sequence_layout.h"
#include "trailscope/trailsim/sequence_writer.h"

namespace {

using namespace trailscope;
namespace fs = std::filesystem;

constexpr int kFrames = 50;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// A trailsim flight's frames, rendered once per process.
const std::vector<cv::Mat>& flight() {
  static const std::vector<cv::Mat> frames = [] {
    const std::string d =
        (fs::temp_directory_path() / "trailscope_sink_run_benchmark_flight").string();
    fs::remove_all(d);
    namespace sim = trailscope::trailsim;
    const sim::World world = sim::make_world(sim::scenario_by_name("curved"), 1, kFrames);
    const sim::WriteSummary s =
        sim::write_sequence(world, sim::camera_for_size(640, 480), kFrames, d);
    if (!s.ok()) throw std::runtime_error(s.reason);
    std::vector<cv::Mat> out;
    for (int i = 0; i < kFrames; ++i)
      out.push_back(cv::imread(records::SequenceFramePath(d, records::kSequenceRgbFolder, i)));
    fs::remove_all(d);
    return out;
  }();
  return frames;
}

// What the detector, the validator and the depth source say of frame i.
struct FramePackets {
  std::shared_ptr<Frame> frame;
  std::shared_ptr<TrailEstimate> trail;
  std::shared_ptr<Validation> validation;
  std::shared_ptr<CameraPose> pose;
};

FramePackets packets(int i) {
  using testing::NodeHarness;
  const int64_t t_ns = 1'000'000'000 + i * 20'000'000LL;
  FramePackets p;
  p.frame = NodeHarness::Make<Frame>(i, t_ns);
  p.frame->bgr = flight()[i % kFrames];
  cv::cvtColor(p.frame->bgr, p.frame->grey, cv::COLOR_BGR2GRAY);
  auto camera = std::make_shared<CameraModel>();
  camera->width = 640, camera->height = 480;
  camera->fx = camera->fy = 500, camera->cx = 320, camera->cy = 240;
  p.frame->camera = camera;
  p.trail = NodeHarness::Make<TrailEstimate>(i, t_ns);
  p.trail->valid = true;
  p.trail->image_size = {640, 480};
  p.trail->region = cv::Mat::zeros(60, 80, CV_8U);
  const std::vector<cv::Point> wedge{{30 + i % 5, 59}, {50, 59}, {44, 20}, {38, 20}};
  cv::fillConvexPoly(p.trail->region, wedge, 255);
  p.trail->centroid = {320, 300}, p.trail->bbox = {240, 160, 160, 320};
  p.trail->direction_rad = 0.1, p.trail->peak = 0.8, p.trail->area_px = 30000;
  p.trail->used_obstacles = cv::Mat::zeros(60, 80, CV_8U);
  cv::circle(p.trail->used_obstacles, {10 + i % 7, 30}, 6, 255, -1);
  cv::circle(p.trail->used_obstacles, {65, 25 + i % 3}, 4, 255, -1);
  p.validation = NodeHarness::Make<Validation>(i, t_ns);
  p.validation->status = ValidationStatus::kOk, p.validation->confidence = 0.9;
  p.pose = NodeHarness::Make<CameraPose>(i, t_ns);
  p.pose->tracking = TrackingState::kOk;
  p.pose->T_world_cam.t = Eigen::Vector3d(0.01 * i, 0, 0);
  return p;
}

// One run of kFrames frames through sink_run with the parameters `params`.
void sink_run(benchmark::State& state, const std::string& params) {
  const host::NodeClassInfo cls = builtin::sink_run_class();
  std::vector<FramePackets> input;
  for (int i = 0; i < kFrames; ++i) input.push_back(packets(i));
  const std::string out = (fs::temp_directory_path() / "trailscope_sink_run_benchmark").string();
  double caller_s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(out);
    auto h = testing::NodeHarness::FromFactory(
        cls.contract, [&cls] { return cls.create(nullptr); }, cls.destroy, "out");
    h.CheckPackets(false);
    state.ResumeTiming();
    const double t0 = thread_cpu_s();
    Status st = h.Configure("output: " + out + "\n" + params);
    for (const FramePackets& p : input) {
      if (!st.ok()) break;
      h.Push("trail", p.trail);
      h.Push("validation", p.validation);
      h.Push("poses", p.pose);
      st = h.Push("frames", p.frame);
    }
    caller_s += thread_cpu_s() - t0;  // process() calls; finish() joins the writer
    if (st.ok()) st = h.Finish();
    if (!st.ok()) {
      state.SkipWithError(st.message().c_str());
      break;
    }
  }
  state.counters["caller_ms_per_frame"] =
      benchmark::Counter(1e3 * caller_s / (double(state.iterations()) * kFrames));
  state.counters["frames"] = benchmark::Counter(kFrames, benchmark::Counter::kIsIterationInvariant);
  fs::remove_all(out);
}

// The default run: frames.jsonl, trajectory.txt and overlay.mp4.
void BM_SinkRunOverlay(benchmark::State& state) { sink_run(state, "overlay: true"); }
// --save-masks (eval's runs and ident.sh): two mask PNGs a frame besides the overlay.
void BM_SinkRunOverlayAndMasks(benchmark::State& state) {
  sink_run(state, "overlay: true\nsave_masks: true");
}
// The records alone.
void BM_SinkRunRecordsOnly(benchmark::State& state) { sink_run(state, "overlay: false"); }

BENCHMARK(BM_SinkRunOverlay)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_SinkRunOverlayAndMasks)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_SinkRunRecordsOnly)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

// Image buffers stay in the heap, as trailscope's main() keeps them (cli/trailscope_main.cpp):
// without it every 640x480 buffer is a fresh mmap and its page faults.
int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
