// Nothing lost, nothing silent (issue 18): full disks, signals and crashing plugins, each through
// the command line in a child process, so that its exit status and what it leaves behind can be
// checked. A full disk is simulated without a small filesystem: /dev/full (every write ENOSPC) and
// RLIMIT_FSIZE (writes past the limit EFBIG), both of which also bind root.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <trailscope/records/frames_jsonl.h>
#include <trailscope/records/summary_json.h>
#include <unistd.h>

#include <chrono>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "graph_test_util.h"

using namespace trailscope;
using namespace trailscope::testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// The command line in a child, its stdout and stderr into `log`, with an optional file-size limit.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log,
            rlim_t fsize = RLIM_INFINITY) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1), dup2(fd, 2);
    if (fsize != RLIM_INFINITY) {
      const rlimit lim{fsize, fsize};
      setrlimit(RLIMIT_FSIZE, &lim);
    }
    std::vector<char*> argv{const_cast<char*>(TRAILSCOPE_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(TRAILSCOPE_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

// The exit status as a shell reports it (128 + N for a process ended by signal N); -1 after
// `timeout_s` (the child is killed).
int wait_exit(pid_t pid, double timeout_s = 60) {
  const auto t0 = Clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(Clock::now() - t0).count() > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

size_t count_lines(const fs::path& p) {
  const std::string s = read_file(p);
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

// Waits until `p` has at least n lines (the run is under way); false after 30 s.
bool wait_lines(const fs::path& p, size_t n) {
  const auto t0 = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - t0).count() < 30) {
    if (fs::exists(p) && count_lines(p) >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// A graph of the test plugins: `frames` synthetic frames of WxH, a node that sleeps `sleep_ms`
// per frame, one that fails as `when` says on frame 1, and the run outputs.
std::string graph(const TempDir& dir, int frames, double sleep_ms, const std::string& when,
                  bool overlay, const std::string& size = "width: 64, height: 48",
                  const std::string& boom_keys = "") {
  return dir.file("g.yaml", "trailscope: 1\nplugin_paths: [ " + std::string(TEST_PLUGIN_DIR) +
                                " ]\nnodes:\n"
                                "  - id: src\n    plugin: test_nodes\n    node: synthetic_source\n"
                                "    params: { frames: " +
                                std::to_string(frames) + ", " + size +
                                " }\n"
                                "  - id: slow\n    plugin: test_nodes\n    node: fast_node\n"
                                "    params: { sleep_ms: " +
                                std::to_string(sleep_ms) +
                                " }\n    inputs: { frames: src/frames }\n"
                                "  - id: boom\n    plugin: test_nodes\n    node: thrower\n"
                                "    params: { when: " +
                                when + " }\n    inputs: { frames: slow/seen }\n" + boom_keys +
                                "  - id: out\n    plugin: sink_run\n    params: { overlay: " +
                                (overlay ? "true" : "false") +
                                " }\n    inputs: { frames: boom/frames_out }\n");
}

struct CliRun {
  int code;
  std::string log;
  fs::path out;
};

CliRun run(const TempDir& dir, const std::string& g, rlim_t fsize = RLIM_INFINITY,
           std::vector<std::string> extra = {}) {
  CliRun r;
  r.out = dir.path() / "out";
  std::vector<std::string> args{"run", g, "--output", r.out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const fs::path log = dir.path() / "log.txt";
  r.code = wait_exit(spawn(args, log, fsize));
  r.log = read_file(log);
  return r;
}

// Every output that must parse does, and frames.jsonl ends after a whole line.
void expect_whole_outputs(const fs::path& out) {
  const std::string frames = read_file(out / "frames.jsonl");
  if (!frames.empty()) {
    EXPECT_EQ(frames.back(), '\n') << "frames.jsonl ends mid-line";
  }
  EXPECT_NO_THROW(records::ReadFramesJsonl((out / "frames.jsonl").string()));
}

records::SummaryRecord summary(const fs::path& out) {
  return records::ReadSummaryJson((out / "summary.json").string());
}

TEST(FullDisk, AFileSizeLimitMidRunFailsNamingTheFileAndKeepsWholeLines) {
  TempDir dir;
  // ~250 bytes a line: the 16 KiB limit is reached after some 60 of 400 frames.
  CliRun r = run(dir, graph(dir, 400, 0, "never", false), 16 * 1024);
  EXPECT_EQ(r.code, 1) << r.log;
  const std::string file = (r.out / "frames.jsonl").string();
  EXPECT_NE(r.log.find("cannot write " + file + ": File too large"), std::string::npos) << r.log;
  expect_whole_outputs(r.out);
  const size_t written = count_lines(r.out / "frames.jsonl");
  EXPECT_GT(written, 10u);
  EXPECT_LT(written, 400u);
  const records::SummaryRecord s = summary(r.out);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("cannot write " + file), std::string::npos) << s.error;
}

TEST(FullDisk, ADiskAlreadyFullFailsAtTheFirstFrame) {
  TempDir dir;
  fs::create_directories(dir.path() / "out");
  fs::create_symlink("/dev/full", dir.path() / "out" / "frames.jsonl");
  CliRun r = run(dir, graph(dir, 10, 0, "never", false));
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find("frames.jsonl: No space left on device"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("at frame 0"), std::string::npos) << r.log;
  const records::SummaryRecord s = summary(r.out);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("No space left on device"), std::string::npos) << s.error;
}

TEST(FullDisk, ACutOverlayVideoIsAFailure) {
  TempDir dir;
  // 60 frames of 320x240: frames.jsonl stays under 24 KiB, the video does not.
  CliRun r = run(dir, graph(dir, 60, 0, "never", true, "width: 320, height: 240"), 24 * 1024);
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find("overlay.mp4"), std::string::npos) << r.log;
  EXPECT_EQ(count_lines(r.out / "frames.jsonl"), 60u) << r.log;
  EXPECT_FALSE(summary(r.out).ok);
}

TEST(FullDisk, AnUnwritableSummaryFailsTheRun) {
  // In-process: the summary's folder is not a folder.
  TempDir dir;
  host::GraphOverrides ov;
  ov.output = (dir.path() / "out").string();
  const std::string g = graph(dir, 3, 0, "never", false);
  ov.plugin_paths.push_back(TEST_PLUGIN_DIR);
  host::PluginRegistry reg({});
  host::register_builtins(&reg);
  host::ValidatedGraph vg;
  std::vector<host::Diagnostic> diags;
  ASSERT_TRUE(host::load_graph(g, ov, &reg, &vg, &diags));
  host::RunOptions opt;
  opt.summary_path = "/dev/full/summary.json";
  host::Runner runner(std::move(vg), opt);
  std::string err;
  ASSERT_TRUE(runner.configure(&err)) << err;
  const host::RunResult result = runner.run();
  EXPECT_FALSE(result.ok);
  EXPECT_EQ(result.error, "cannot write /dev/full/summary.json: Not a directory");
}

TEST(FullDisk, AnEarlierSummaryNeverStandsBesideNewOutputs) {
  TempDir dir;
  // An earlier good run's summary, then a run whose configure fails: the summary says so.
  CliRun good = run(dir, graph(dir, 3, 0, "never", false));
  ASSERT_EQ(good.code, 0) << good.log;
  ASSERT_TRUE(summary(good.out).ok);
  CliRun bad = run(dir, graph(dir, 3, 0, "configure", false));
  EXPECT_EQ(bad.code, 1) << bad.log;
  const records::SummaryRecord s = summary(bad.out);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("node 'boom' (thrower): configure failed"), std::string::npos) << s.error;
  EXPECT_NE(s.error.find("deliberate configure failure"), std::string::npos) << s.error;
  // A summary.json that cannot be removed (a folder with something in it) stops the run at once.
  fs::remove(bad.out / "summary.json");
  fs::create_directories(bad.out / "summary.json" / "x");
  CliRun blocked = run(dir, graph(dir, 3, 0, "never", false));
  EXPECT_EQ(blocked.code, 1) << blocked.log;
  EXPECT_NE(blocked.log.find("cannot remove the earlier"), std::string::npos) << blocked.log;
}

// SIGINT or SIGTERM once a few frames are out: the run ends after the frame it is on, with every
// output finished.
void interrupt_once(int sig, int expected_code, const char* name, bool realtime = false) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  std::vector<std::string> args{"run", graph(dir, 2000, 20, "never", true), "--output",
                                out.string()};
  if (realtime) args.push_back("--realtime");
  const pid_t pid = spawn(args, dir.path() / "log.txt");
  ASSERT_TRUE(wait_lines(out / "frames.jsonl", 3));
  kill(pid, sig);
  const int code = wait_exit(pid);
  const std::string log = read_file(dir.path() / "log.txt");
  EXPECT_EQ(code, expected_code) << log;
  expect_whole_outputs(out);
  const records::SummaryRecord s = summary(out);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find(std::string("interrupted (") + name + ")"), std::string::npos) << s.error;
  if (realtime) {
    // Frames the slow node could not keep up with are dropped and counted, not written.
    EXPECT_EQ(static_cast<int64_t>(count_lines(out / "frames.jsonl")) + s.dropped, s.frames);
    return;
  }
  EXPECT_EQ(static_cast<size_t>(s.frames), count_lines(out / "frames.jsonl"));
  EXPECT_LT(s.frames, 2000);
  EXPECT_EQ(s.nodes.at("slow").calls, s.frames);
  // The overlay was finished: it opens and holds a frame for every line of frames.jsonl.
  cv::VideoCapture video((out / "overlay.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(static_cast<int64_t>(video.get(cv::CAP_PROP_FRAME_COUNT)), s.frames);
}

// sink_run writes masks and the overlay on a writer thread behind a queue (issue 16): a run that
// fails mid-way still has, for every frame in frames.jsonl, both masks (whole PNGs of the frame's
// size) and its overlay frame. 640x480, so that a mask or video frame is not free to make.
void expect_every_frame_written_before_the_failure(bool realtime) {
  TempDir dir;
  std::vector<std::string> extra{"--save-masks"};
  if (realtime) extra.push_back("--realtime");
  CliRun r =
      run(dir, graph(dir, 80, 0, "process_status, from: 40", true, "width: 640, height: 480"),
          RLIM_INFINITY, extra);
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find("deliberate process error status"), std::string::npos) << r.log;
  expect_whole_outputs(r.out);
  const std::vector<records::FrameRecord> frames =
      records::ReadFramesJsonl((r.out / "frames.jsonl").string());
  if (!realtime) {
    EXPECT_EQ(frames.size(), 40u);  // frames 0-39 passed the failing node
  } else {
    EXPECT_GT(frames.size(), 0u);
    EXPECT_LE(frames.size(), 40u);
  }
  for (const records::FrameRecord& f : frames)
    for (const char* kind : {"_trail.png", "_obstacles.png"}) {
      char name[32];
      std::snprintf(name, sizeof name, "%06lld%s", static_cast<long long>(f.seq), kind);
      const cv::Mat mask = cv::imread((r.out / "masks" / name).string(), cv::IMREAD_UNCHANGED);
      EXPECT_EQ(mask.size(), cv::Size(640, 480)) << name;
    }
  cv::VideoCapture video((r.out / "overlay.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(static_cast<size_t>(video.get(cv::CAP_PROP_FRAME_COUNT)), frames.size());
  EXPECT_FALSE(summary(r.out).ok);
}

TEST(FailedRun, EveryFrameBeforeTheFailureHasItsMasksAndOverlayFrame) {
  expect_every_frame_written_before_the_failure(false);
}

TEST(FailedRun, EveryFrameBeforeTheFailureHasItsMasksAndOverlayFrameInRealtime) {
  expect_every_frame_written_before_the_failure(true);
}

TEST(Signals, SigintEndsTheRunCleanlyWith130) { interrupt_once(SIGINT, 130, "SIGINT"); }
TEST(Signals, SigtermEndsTheRunCleanlyWith143) { interrupt_once(SIGTERM, 143, "SIGTERM"); }
TEST(Signals, SigintEndsARealtimeRunCleanly) { interrupt_once(SIGINT, 130, "SIGINT", true); }

TEST(Signals, ASecondSignalEndsTheRunAtOnce) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  // Each frame takes 10 s: the first SIGINT waits for it, the second does not.
  const pid_t pid = spawn({"run", graph(dir, 5, 10000, "never", false), "--output", out.string()},
                          dir.path() / "log.txt");
  // frames.jsonl exists once the sink is configured, after the handlers are in place.
  ASSERT_TRUE(wait_lines(out / "frames.jsonl", 0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto t0 = Clock::now();
  kill(pid, SIGINT);
  const int code = wait_exit(pid, 5);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 3.0);
  const std::string log = read_file(dir.path() / "log.txt");
  EXPECT_EQ(code, 130) << log;
  const records::SummaryRecord s = summary(out);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find("interrupted twice (SIGINT): stopped at once in node 'slow' (fast_node) "
                         "during process() at frame 0"),
            std::string::npos)
      << s.error;
}

// A plugin that crashes: the process still dies of it, but says which node, doing what, at which
// frame, and leaves a summary that says so.
void expect_crash_named(const std::string& when, bool realtime, int expected_code,
                        const std::string& expected) {
  TempDir dir;
  std::vector<std::string> extra;
  if (realtime) extra.push_back("--realtime");
  CliRun r = run(dir, graph(dir, 10, 0, when, false), RLIM_INFINITY, extra);
  EXPECT_EQ(r.code, expected_code) << r.log;
  EXPECT_NE(r.log.find(expected), std::string::npos) << r.log;
  const records::SummaryRecord s = summary(r.out);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.error.find(expected), std::string::npos) << s.error;
  if (fs::exists(r.out / "frames.jsonl")) expect_whole_outputs(r.out);
}

TEST(CrashingPlugin, ASegfaultInProcessNamesNodeAndFrame) {
  // Frame 0 passes, frame 1 crashes: frames.jsonl keeps frame 0.
  expect_crash_named("process_segv", false, 128 + SIGSEGV,
                     "fatal signal SIGSEGV (invalid memory access) in node 'boom' (thrower) "
                     "during process() at frame 1");
  expect_crash_named("process_segv", true, 128 + SIGSEGV,
                     "in node 'boom' (thrower) during process() at frame 1");
}

TEST(CrashingPlugin, AnAbortInProcessNamesNodeAndFrame) {
  expect_crash_named("process_abort", false, 128 + SIGABRT,
                     "fatal signal SIGABRT (abort) in node 'boom' (thrower) during process() at "
                     "frame 1");
}

TEST(CrashingPlugin, ASegfaultInConfigureNamesTheNode) {
  expect_crash_named("configure_segv", false, 128 + SIGSEGV,
                     "fatal signal SIGSEGV (invalid memory access) in node 'boom' (thrower) "
                     "during configure()");
}

TEST(CrashingPlugin, ACrashingStaticInitialiserIsRefusedByName) {
  TempDir dir;
  const std::string crashing = std::string(TEST_PLUGIN_DIR) + "/crashing";
  const std::string file = crashing + "/libtrailscope_crash_init.so";
  const fs::path log = dir.path() / "log.txt";
  // `plugins` lists it as refused, goes on, and exits 1.
  EXPECT_EQ(wait_exit(spawn({"plugins", "--plugin-path", crashing}, log)), 1) << read_file(log);
  EXPECT_NE(read_file(log).find("refused: plugin " + file +
                                " refused: crashed while loading (its static initialisers or "
                                "descriptor): signal 11 (Segmentation fault)"),
            std::string::npos)
      << read_file(log);
  // `validate` and `run` load only the plugins the graph names, without a probe (it would double
  // their load time): the crash report names the file.
  const std::string g = dir.file("g.yaml", "trailscope: 1\nplugin_paths: [ " + crashing +
                                               " ]\nnodes:\n  - id: x\n    plugin: crash_init\n");
  EXPECT_EQ(wait_exit(spawn({"validate", g}, log)), 128 + SIGSEGV) << read_file(log);
  EXPECT_NE(read_file(log).find("fatal signal SIGSEGV (invalid memory access) in plugin file " +
                                file + " during loading"),
            std::string::npos)
      << read_file(log);
}

}  // namespace

namespace {

TEST(Watchdog, AHungNodeEndsTheRunNamingNodeAndFrame) {
  TempDir dir;
  const auto t0 = Clock::now();
  CliRun r = run(dir, graph(dir, 10, 0, "process_hang", false, "width: 64, height: 48",
                            "    timeout_ms: 300\n"));
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 10.0);
  const std::string expected =
      "watchdog: no return within timeout_ms 300 in node 'boom' (thrower) during process() at "
      "frame 1";
  EXPECT_EQ(r.code, 1) << r.log;
  EXPECT_NE(r.log.find(expected), std::string::npos) << r.log;
  const records::SummaryRecord s = summary(r.out);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.error, expected);
  EXPECT_EQ(s.frames, 1);
  expect_whole_outputs(r.out);
}

TEST(Watchdog, ATimeoutMustBeAPositiveNumber) {
  TempDir dir;
  for (const char* bad : {"0", "-5", "soon", "[1]", ".nan"}) {
    const std::string g = graph(dir, 3, 0, "never", false, "width: 64, height: 48",
                                std::string("    timeout_ms: ") + bad + "\n");
    const fs::path log = dir.path() / "log.txt";
    EXPECT_EQ(wait_exit(spawn({"validate", g}, log)), 2) << bad;
    EXPECT_NE(read_file(log).find("'timeout_ms' must be a positive number of milliseconds"),
              std::string::npos)
        << read_file(log);
  }
  // A node that returns in time is not touched.
  CliRun r =
      run(dir, graph(dir, 5, 5, "never", false, "width: 64, height: 48", "    timeout_ms: 2000\n"));
  EXPECT_EQ(r.code, 0) << r.log;
}

}  // namespace

namespace {

TEST(RealtimePacing, AJumpInTheTimestampsIsReportedNotWaitedOut) {
  // Frame 3 is stamped 1e6 s after frame 2: paced like a camera, the run would sleep 11.6 days.
  TempDir dir;
  const std::string g =
      dir.file("g.yaml", "trailscope: 1\nplugin_paths: [ " + std::string(TEST_PLUGIN_DIR) +
                             " ]\nnodes:\n  - id: src\n    plugin: test_nodes\n"
                             "    node: synthetic_source\n    params: { frames: 6, jump_at: 3 }\n"
                             "  - id: out\n    plugin: sink_run\n    params: { overlay: false }\n"
                             "    inputs: { frames: src/frames }\n");
  const auto t0 = Clock::now();
  const fs::path log = dir.path() / "log.txt", out = dir.path() / "out";
  const int code = wait_exit(spawn({"run", g, "--output", out.string(), "--realtime"}, log), 20);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t0).count(), 10.0);
  EXPECT_EQ(code, 0) << read_file(log);
  EXPECT_NE(read_file(log).find("frame 3: its time is 1000000."), std::string::npos)
      << read_file(log);
  EXPECT_NE(read_file(log).find("s ahead of the realtime clock; pacing skips the gap"),
            std::string::npos)
      << read_file(log);
  EXPECT_EQ(count_lines(out / "frames.jsonl"), 6u);
}

}  // namespace

namespace {

TEST(Noise, ABadVideoGetsOurMessageAloneWithoutLibraryNoise) {
  TempDir dir;
  const std::string video = (dir.path() / "clip.mp4").string();
  {
    cv::VideoWriter w(video, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 25, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 30; ++i) w.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 8, 0, 0)));
  }
  fs::resize_file(video, fs::file_size(video) / 3);  // no moov atom: FFmpeg and GStreamer complain
  const std::string g =
      dir.file("g.yaml",
               "trailscope: 1\nnodes:\n  - id: video\n    plugin: source_video\n"
               "  - id: out\n    plugin: sink_run\n    params: { overlay: false }\n"
               "    inputs: { frames: video/frames }\n");
  const fs::path log = dir.path() / "log.txt";
  EXPECT_EQ(
      wait_exit(spawn(
          {"run", g, "--input", video, "--output", (dir.path() / "o").string(), "--quiet"}, log)),
      1);
  const std::string text = read_file(log);
  EXPECT_NE(text.find(video + "' cannot be opened"), std::string::npos) << text;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    EXPECT_EQ(line.rfind("[trailscope] ", 0), 0u) << "not our line: '" << line << "'\n" << text;
}

}  // namespace
