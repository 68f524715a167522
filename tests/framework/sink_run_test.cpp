// sink_run's writer (issue 16): the slow writes run on a thread behind a bounded queue
// (framework/src/builtin/write_queue.h), in order, and none is lost on any way out of a run.
#include <gtest/gtest.h>
#include <trailscope/host/registry.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <future>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <thread>

#include "../../framework/src/builtin/builtins.h"
#include "../../framework/src/builtin/write_queue.h"
#include "graph_test_util.h"

using namespace trailscope;
namespace fs = std::filesystem;

namespace {

TEST(WriteQueue, RunsEveryJobInOrderBeforeFinishReturns) {
  std::vector<int> ran;
  builtin::WriteQueue q(3);
  for (int i = 0; i < 50; ++i)
    q.Submit([&ran, i](std::string*) {
      ran.push_back(i);
      return true;
    });
  EXPECT_EQ(q.Finish(), "");
  ASSERT_EQ(ran.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(ran[i], i);
}

TEST(WriteQueue, HoldsAtMostItsCapacityWhileTheWriterIsBusy) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> submitted{0}, ran{0};
  builtin::WriteQueue q(4);
  std::thread producer([&] {
    for (int i = 0; i < 10; ++i) {
      q.Submit([&, i](std::string*) {
        if (i == 0) released.wait();  // the writer is held on the first job
        ++ran;
        return true;
      });
      ++submitted;
    }
  });
  // The first job runs (held), 4 wait in the queue; the 6th Submit cannot return until the writer
  // moves. However long the producer has, it never gets further.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_LE(submitted.load(), 5);
  EXPECT_EQ(ran.load(), 0);
  release.set_value();
  producer.join();
  EXPECT_EQ(q.Finish(), "");
  EXPECT_EQ(ran.load(), 10);
}

TEST(WriteQueue, KeepsTheFirstErrorAndStillRunsTheJobsAfterIt) {
  int ran = 0;
  builtin::WriteQueue q(2);
  q.Submit([&](std::string*) { return ++ran, true; });
  q.Submit([&](std::string* e) { return ++ran, *e = "cannot write a.png: disk full", false; });
  q.Submit([&](std::string*) -> bool {
    ++ran;
    throw std::runtime_error("cannot encode b.png");
  });
  q.Submit([&](std::string*) { return ++ran, true; });
  EXPECT_EQ(q.Finish(), "cannot write a.png: disk full");
  EXPECT_EQ(ran, 4);
  EXPECT_EQ(q.Error(), "cannot write a.png: disk full");
}

TEST(WriteQueue, AnExceptionIsAnErrorWithItsMessage) {
  builtin::WriteQueue q(2);
  q.Submit([](std::string*) -> bool { throw std::runtime_error("cannot encode b.png"); });
  EXPECT_EQ(q.Finish(), "cannot encode b.png");
}

TEST(WriteQueue, TheDestructorRunsWhatIsQueued) {
  std::atomic<int> ran{0};
  {
    builtin::WriteQueue q(8);
    for (int i = 0; i < 20; ++i)
      q.Submit([&](std::string*) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return ++ran, true;
      });
  }
  EXPECT_EQ(ran.load(), 20);
}

TEST(WriteQueue, AJobSubmittedAfterFinishRunsAtOnce) {
  builtin::WriteQueue q(2);
  EXPECT_EQ(q.Finish(), "");
  bool ran = false;
  q.Submit([&](std::string*) { return ran = true; });
  EXPECT_TRUE(ran);
  EXPECT_EQ(q.Finish(), "");
}

// sink_run in the node harness, 640x480 frames with a detector estimate.
trailscope::testing::NodeHarness Sink() {
  static const host::NodeClassInfo cls = builtin::sink_run_class();
  return trailscope::testing::NodeHarness::FromFactory(
      cls.contract, [] { return cls.create(nullptr); }, cls.destroy, "out");
}

Status PushFrame(trailscope::testing::NodeHarness& h, int seq) {
  const int64_t t_ns = 1'000'000'000 + seq * 20'000'000LL;
  auto trail = trailscope::testing::NodeHarness::Make<TrailEstimate>(seq, t_ns);
  trail->valid = true, trail->image_size = {640, 480};
  trail->region = cv::Mat::zeros(60, 80, CV_8U);
  trail->region(cv::Rect(30, 20 + seq % 10, 20, 30)).setTo(255);
  trail->centroid = {320, 300}, trail->bbox = {240, 160, 160, 240}, trail->area_px = 38400;
  trail->used_obstacles = cv::Mat::zeros(60, 80, CV_8U);
  trail->used_obstacles(cv::Rect(seq % 70, 5, 10, 10)).setTo(255);
  EXPECT_TRUE(h.Push("trail", trail).ok());
  auto frame = trailscope::testing::NodeHarness::Make<Frame>(seq, t_ns);
  frame->bgr = cv::Mat(480, 640, CV_8UC3, cv::Scalar(seq, 100, 200));
  cv::cvtColor(frame->bgr, frame->grey, cv::COLOR_BGR2GRAY);
  return h.Push("frames", frame);
}

// The masks of frame `seq` as sink_run writes them: the region and the used obstacles at 640x480.
void ExpectMasksOf(const fs::path& out, int seq) {
  char name[32];
  std::snprintf(name, sizeof name, "%06d", seq);
  const cv::Mat trail = cv::imread((out / "masks" / (std::string(name) + "_trail.png")).string(),
                                   cv::IMREAD_UNCHANGED);
  const cv::Mat obst = cv::imread((out / "masks" / (std::string(name) + "_obstacles.png")).string(),
                                  cv::IMREAD_UNCHANGED);
  ASSERT_EQ(trail.size(), cv::Size(640, 480)) << name;
  ASSERT_EQ(obst.size(), cv::Size(640, 480)) << name;
  EXPECT_EQ(cv::countNonZero(trail), 20 * 30 * 64) << name;
  EXPECT_EQ(cv::countNonZero(obst), 10 * 10 * 64) << name;
}

TEST(SinkRunWriter, ANodeDestroyedWithoutFinishStillWritesEveryFramesMasks) {
  trailscope::testing::TempDir dir;
  const fs::path out = dir.path() / "out";
  {
    auto h = Sink();
    ASSERT_TRUE(h.Configure("output: " + out.string() + "\nsave_masks: true\noverlay: true").ok());
    for (int i = 0; i < 40; ++i) ASSERT_TRUE(PushFrame(h, i).ok());
  }  // no Finish(): a host that tears the node down on its way out
  for (int i = 0; i < 40; ++i) ExpectMasksOf(out, i);
  EXPECT_FALSE(fs::exists(out / "masks" / "000040_trail.png"));
}

TEST(SinkRunWriter, FinishWritesEveryFrameAndTheOverlayHoldsThemAll) {
  trailscope::testing::TempDir dir;
  const fs::path out = dir.path() / "out";
  auto h = Sink();
  ASSERT_TRUE(h.Configure("output: " + out.string() + "\nsave_masks: true\noverlay: true").ok());
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(PushFrame(h, i).ok());
  ASSERT_TRUE(h.Finish().ok());
  for (int i = 0; i < 30; ++i) ExpectMasksOf(out, i);
  cv::VideoCapture video((out / "overlay.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  EXPECT_EQ(video.get(cv::CAP_PROP_FRAME_COUNT), 30);
}

TEST(SinkRunWriter, AMaskThatCannotBeWrittenFailsTheRunNamingTheFile) {
  trailscope::testing::TempDir dir;
  const fs::path out = dir.path() / "out";
  fs::create_directories(out);
  dir.file("out/masks", "a file where the masks folder goes\n");  // refused even to root
  auto h = Sink();
  ASSERT_TRUE(h.Configure("output: " + out.string() + "\nsave_masks: true\noverlay: false").ok());
  Status st = Status::Ok();
  for (int i = 0; i < 40 && st.ok(); ++i) st = PushFrame(h, i);
  if (st.ok()) st = h.Finish();  // the writer's error comes at a later frame or at the end
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find((out / "masks" / "000000_trail.png").string()), std::string::npos)
      << st.message();
  // The lines are written as the frames come: none is lost to the writer's failure.
  EXPECT_GE(std::count(std::istreambuf_iterator<char>(std::ifstream(out / "frames.jsonl").rdbuf()),
                       std::istreambuf_iterator<char>(), '\n'),
            1);
}

}  // namespace
