// Bad input gets a clear error naming the file, key or node, a failed run, and the outputs written
// so far left intact.
#include <gtest/gtest.h>
#include <trailscope/records/summary_json.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "graph_test_util.h"

using namespace trailscope;
using namespace trailscope::testing;

namespace {

const char* kVideoGraph = R"(trailscope: 1
nodes:
  - id: video
    plugin: source_video
  - id: out
    plugin: sink_run
    params: { overlay: false }
    inputs: { frames: video/frames }
)";

std::string failure(const GraphRun& r) {
  if (!r.valid) return r.diagnostics.empty() ? "invalid" : r.diagnostics[0].str();
  if (!r.configured) return r.configure_error;
  return r.result.ok ? "" : r.result.error;
}

size_t lines(const std::filesystem::path& p) {
  const std::string s = read_file(p);
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

void write_images(const TempDir& dir, int n) {
  for (int i = 0; i < n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "imgs/%03d.png", i);
    std::filesystem::create_directories(dir.path() / "imgs");
    cv::imwrite((dir.path() / name).string(), cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 10, 0, 0)));
  }
}

TEST(BadInput, MissingVideoNamesTheFile) {
  TempDir dir;
  host::GraphOverrides ov;
  ov.input = (dir.path() / "nope.mp4").string(), ov.output = (dir.path() / "out").string();
  GraphRun r = run_graph(dir.file("g.yaml", kVideoGraph), ov);
  EXPECT_NE(failure(r).find("nope.mp4' does not exist"), std::string::npos) << failure(r);
}

TEST(BadInput, TruncatedVideoIsAnErrorNamingTheFile) {
  TempDir dir;
  const std::string video = (dir.path() / "clip.mp4").string();
  {
    cv::VideoWriter w(video, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 25, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 60; ++i)
      w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 4, 255 - i * 4, 0)));
  }
  const auto size = std::filesystem::file_size(video);
  std::filesystem::resize_file(video, size / 3);
  host::GraphOverrides ov;
  ov.input = video, ov.output = (dir.path() / "out").string();
  GraphRun r = run_graph(dir.file("g.yaml", kVideoGraph), ov);
  const std::string f = failure(r);
  EXPECT_FALSE(f.empty()) << "a truncated video must not pass as a good one";
  EXPECT_NE(f.find(video), std::string::npos) << f;
}

TEST(BadInput, UnreadableImageInFolderStopsTheRunAndKeepsOutputs) {
  TempDir dir;
  write_images(dir, 4);
  std::ofstream(dir.path() / "imgs" / "002.png") << "this is not a png";
  host::GraphOverrides ov;
  ov.input = (dir.path() / "imgs").string(), ov.output = (dir.path() / "out").string();
  GraphRun r = run_graph(dir.file("g.yaml", kVideoGraph), ov);
  ASSERT_TRUE(r.configured) << r.configure_error;
  EXPECT_FALSE(r.result.ok);
  EXPECT_NE(r.result.error.find("002.png' cannot be read"), std::string::npos) << r.result.error;
  EXPECT_EQ(lines(dir.path() / "out" / "frames.jsonl"),
            2u);  // frames 0 and 1 were written and kept
  // summary.json says the run failed and why, read back with the records' reader (libs/records).
  const records::SummaryRecord summary =
      records::ReadSummaryJson((dir.path() / "out" / "summary.json").string());
  EXPECT_FALSE(summary.ok);
  EXPECT_EQ(summary.error, r.result.error);
  EXPECT_EQ(summary.frames, r.result.frames);
}

TEST(BadInput, TimestampsThatRepeatOrGoBackNameTheFrame) {
  TempDir dir;
  write_images(dir, 4);
  for (const char* listing : {"0.0 imgs/000.png\n0.1 imgs/001.png\n0.1 imgs/002.png\n",
                              "0.0 imgs/000.png\n0.2 imgs/001.png\n0.1 imgs/002.png\n"}) {
    std::ofstream(dir.path() / "rgb.txt") << listing;
    host::GraphOverrides ov;
    ov.input = dir.path().string(), ov.output = (dir.path() / "out").string();
    GraphRun r = run_graph(dir.file("g.yaml", kVideoGraph), ov);
    EXPECT_NE(failure(r).find("frame 2 of TUM sequence"), std::string::npos) << failure(r);
    EXPECT_NE(failure(r).find("is not after the previous frame's"), std::string::npos)
        << failure(r);
    EXPECT_EQ(lines(dir.path() / "out" / "frames.jsonl"), 2u);
  }
}

TEST(BadInput, ABagWithoutABagReaderSaysItIsABag) {
  // In-process graphs have no reader registered (the command line registers it when built with
  // ROS): the core still knows a bag by its header and says what is missing.
  TempDir dir;
  const std::string bag = dir.file("flight.bag", std::string("#ROSBAG V2.0\n") + "rest of it");
  host::GraphOverrides ov;
  ov.input = bag, ov.output = (dir.path() / "out").string();
  GraphRun r = run_graph(dir.file("g.yaml", kVideoGraph), ov);
  EXPECT_NE(failure(r).find("' is a ROS bag, but this program was built without ROS support"),
            std::string::npos)
      << failure(r);
}

TEST(BadInput, CameraFileProblemsNameTheFile) {
  TempDir dir;
  write_images(dir, 2);
  host::GraphOverrides ov;
  ov.input = (dir.path() / "imgs").string(), ov.output = (dir.path() / "out").string();
  const std::string graph = dir.file("g.yaml", kVideoGraph);

  ov.camera = (dir.path() / "missing.yaml").string();
  EXPECT_NE(failure(run_graph(graph, ov)).find("missing.yaml' cannot be opened"),
            std::string::npos);

  ov.camera = dir.file("fx.yaml",
                       "image_width: 64\nimage_height: 48\ncamera_matrix: {rows: 3, cols: 3, data: "
                       "[0, 0, 32, 0, 50, 24, 0, 0, 1]}\n");
  std::string f = failure(run_graph(graph, ov));
  EXPECT_NE(f.find("fx.yaml"), std::string::npos) << f;
  EXPECT_NE(f.find("focal lengths must be positive"), std::string::npos) << f;

  ov.camera = dir.file("size.yaml",
                       "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, "
                       "data: [500, 0, 320, 0, 500, 240, 0, 0, 1]}\n");
  f = failure(run_graph(graph, ov));
  EXPECT_NE(f.find("size.yaml' is for 640x480 images but the frames"), std::string::npos) << f;
  EXPECT_NE(f.find("are 64x48"), std::string::npos) << f;

  ov.camera = dir.file("nokey.yaml", "image_width: 64\nimage_height: 48\n");
  f = failure(run_graph(graph, ov));
  EXPECT_NE(f.find("nokey.yaml: missing key 'camera_matrix'"), std::string::npos) << f;
}

const char* kThrowGraph = R"(trailscope: 1
nodes:
  - id: src
    plugin: test_nodes
    node: synthetic_source
    params: { frames: 10 }
  - id: bad
    plugin: test_nodes
    node: thrower
    on_error: ON_ERROR
    params: { when: WHEN }
    inputs: { frames: src/frames }
  - id: out
    plugin: sink_run
    params: { overlay: false }
    inputs: { frames: src/frames }
)";

std::string throw_graph(const std::string& on_error, const std::string& when) {
  std::string g = kThrowGraph;
  g.replace(g.find("ON_ERROR"), 8, on_error);
  g.replace(g.find("WHEN"), 4, when);
  return g;
}

TEST(BadInput, PluginThrowingInConfigureNamesTheNode) {
  TempDir dir;
  host::GraphOverrides ov;
  ov.output = (dir.path() / "out").string();
  GraphRun r = run_graph(dir.file("g.yaml", throw_graph("fail", "configure")), ov);
  ASSERT_TRUE(r.valid);
  EXPECT_FALSE(r.configured);
  EXPECT_NE(r.configure_error.find("node 'bad' (thrower): configure failed"), std::string::npos)
      << r.configure_error;
  EXPECT_NE(r.configure_error.find("deliberate configure failure"), std::string::npos)
      << r.configure_error;
}

TEST(BadInput, PluginThrowingInProcessFailsTheRunWithOnErrorFail) {
  for (const char* when : {"process", "process_status"}) {
    TempDir dir;
    host::GraphOverrides ov;
    ov.output = (dir.path() / "out").string();
    GraphRun r = run_graph(dir.file("g.yaml", throw_graph("fail", when)), ov);
    ASSERT_TRUE(r.configured) << r.configure_error;
    EXPECT_FALSE(r.result.ok);
    EXPECT_NE(r.result.error.find("node 'bad' (thrower) failed at frame 1"), std::string::npos)
        << r.result.error;
    // Frame 0 went through the whole graph before the failure and its line is kept.
    EXPECT_EQ(lines(dir.path() / "out" / "frames.jsonl"), 1u) << when;
  }
}

TEST(BadInput, PluginThrowingInProcessIsCountedWithOnErrorSkip) {
  TempDir dir;
  host::GraphOverrides ov;
  ov.output = (dir.path() / "out").string();
  GraphRun r = run_graph(dir.file("g.yaml", throw_graph("skip", "process")), ov);
  ASSERT_TRUE(r.configured) << r.configure_error;
  EXPECT_TRUE(r.result.ok) << r.result.error;
  EXPECT_EQ(stats(r.result, "bad")->errors, 5);  // seq 1, 3, 5, 7, 9
  EXPECT_EQ(stats(r.result, "bad")->calls, 10);
  EXPECT_EQ(lines(dir.path() / "out" / "frames.jsonl"), 10u);
}

TEST(BadInput, SourceFailureMidRunKeepsOutputs) {
  TempDir dir;
  host::GraphOverrides ov;
  ov.output = (dir.path() / "out").string();
  ov.sets = {"src.fail_at=4"};
  GraphRun r = run_graph(dir.file("g.yaml", throw_graph("fail", "never")), ov);
  ASSERT_TRUE(r.configured) << r.configure_error;
  EXPECT_FALSE(r.result.ok);
  EXPECT_NE(r.result.error.find("synthetic failure at frame 4"), std::string::npos)
      << r.result.error;
  EXPECT_EQ(lines(dir.path() / "out" / "frames.jsonl"), 4u);
}

TEST(BadInput, MissingInputAndOutput) {
  TempDir dir;
  GraphRun r = run_graph(dir.file("g.yaml", kVideoGraph), {});
  const std::string f = failure(r);
  EXPECT_TRUE(f.find("no input given") != std::string::npos ||
              f.find("no output folder") != std::string::npos)
      << f;
}

}  // namespace

namespace {

// The listing layouts (TUM, EuRoC, trailsim): frames, timestamps, and a malformed line named by
// file:line.
TEST(SourceLayouts, TumEurocAndTrailsimListingsAreRead) {
  TempDir dir;
  for (int i = 0; i < 3; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(i * 40, 10, 10));
    for (const char* sub : {"tum/rgb/", "euroc/mav0/cam0/data/", "sim/rgb/"}) {
      std::filesystem::create_directories(dir.path() / sub);
      cv::imwrite((dir.path() / sub / name).string(), img);
    }
  }
  dir.file("tum/rgb.txt",
           "# timestamp filename\n1.5 rgb/000000.png\n1.6 rgb/000001.png\n1.7 rgb/000002.png\n");
  dir.file("euroc/mav0/cam0/data.csv",
           "#timestamp [ns],filename\n1000,000000.png\n2000,000001.png\r\n3000,000002.png\n");
  dir.file("sim/times.txt", "0.00\n0.02\n0.04\n");
  const std::string graph = dir.file("g.yaml", kVideoGraph);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tum", "\"t_ns\":1700000000"}, {"euroc", "\"t_ns\":3000"}, {"sim", "\"t_ns\":40000000"}};
  for (const auto& [name, last_t] : cases) {
    host::GraphOverrides ov;
    ov.input = (dir.path() / name).string(), ov.output = (dir.path() / ("out_" + name)).string();
    GraphRun r = run_graph(graph, ov);
    ASSERT_TRUE(r.configured) << name << ": " << r.configure_error;
    ASSERT_TRUE(r.result.ok) << name << ": " << r.result.error;
    const std::string frames = read_file(dir.path() / ("out_" + name) / "frames.jsonl");
    EXPECT_EQ(std::count(frames.begin(), frames.end(), '\n'), 3) << name;
    EXPECT_NE(frames.find(last_t), std::string::npos) << name << "\n" << frames;
  }
  dir.file("euroc/mav0/cam0/data.csv", "#timestamp [ns],filename\n1000,000000.png\nbroken line\n");
  host::GraphOverrides ov;
  ov.input = (dir.path() / "euroc").string(), ov.output = (dir.path() / "out_bad").string();
  const std::string f = failure(run_graph(graph, ov));
  EXPECT_NE(f.find("data.csv:3: expected 'timestamp_ns,filename', got 'broken line'"),
            std::string::npos)
      << f;
}

}  // namespace
