// LsdSlam with mapping on a thread of its own (realtime): a mapping thread that keeps up gives the
// inline results bit for bit (but the two-view start's frame, whose map the thread makes); tracking
// never waits for mapping; what mapping falls behind on it skips, every keyframe asked for is
// made, and keyframes still come out in revision order.
#include <gtest/gtest.h>

#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "flight_runner.h"
#include "trailscope/depth_lsd/lsd_slam.h"

namespace trailscope::depth_lsd {
namespace {

using testing::CorridorSequence;
using testing::RunSequence;

constexpr int kFrames = 80;
constexpr double kLength = 1.6;  // metres down the corridor

bool SameMat(const cv::Mat& x, const cv::Mat& y) {
  return x.size() == y.size() && x.type() == y.type() &&
         std::memcmp(x.data, y.data, x.total() * x.elemSize()) == 0;
}

// What the mapping thread handed over, in order.
struct Collected {
  std::mutex m;
  std::vector<KeyframeSnapshot> snapshots;
  void Add(const MapUpdate& u) {
    std::lock_guard<std::mutex> lock(m);
    for (const auto& s : u.changed) snapshots.push_back(s);
  }
};

TEST(MappingThreadTest, AThreadWaitedForAfterEveryFrameGivesTheInlineResults) {
  const auto& seq = CorridorSequence(320, 240, kFrames, kLength);
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  const auto inline_run = RunSequence(seq, o, 5);
  ASSERT_GE(inline_run.keyframes, 3);

  LsdSlam slam(o, testing::ToIntrinsics(seq.k), 5);
  Collected got;
  std::map<int, KeyframeSnapshot> latest;
  slam.StartMappingThread([&](MapUpdate u) { got.Add(u); });
  int start = -1;  // the frame the two-view start's motion came from
  for (int i = 0; i < kFrames; ++i) {
    const TrackResult r = slam.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
    EXPECT_TRUE(r.changed_keyframes.empty()) << "frame " << i;  // the map is mapping's
    slam.WaitUntilMapped();
    const TrackResult& want = inline_run.results[i];
    if (start < 0 && want.pose_valid) {
      // Inline this frame is posed against the map made in the same call; threaded the map is
      // the mapping thread's job, and tracking starts on it with the next frame.
      start = i;
      EXPECT_EQ(want.state, TrackingState::kOk);
      EXPECT_EQ(r.state, TrackingState::kInitializing) << r.reason;
      EXPECT_FALSE(r.pose_valid);
      continue;
    }
    ASSERT_EQ(r.pose_valid, want.pose_valid) << "frame " << i;
    EXPECT_EQ(r.state, want.state) << "frame " << i;
    EXPECT_EQ(r.is_new_keyframe, want.is_new_keyframe) << "frame " << i;
    EXPECT_TRUE(r.T_world_cam.Matrix() == want.T_world_cam.Matrix()) << "frame " << i;
  }
  slam.StopMappingThread();
  ASSERT_GT(start, 0);
  ASSERT_FALSE(got.snapshots.empty());
  EXPECT_EQ(got.snapshots.front().revision, 0);  // the two-view start's keyframe, first
  EXPECT_LT(got.snapshots.front().seq, start);
  for (const auto& s : got.snapshots) {
    auto it = latest.find(s.id);
    if (it != latest.end()) {
      EXPECT_GT(s.revision, it->second.revision) << "keyframe " << s.id;
    }
    latest[s.id] = s;
  }
  ASSERT_EQ(latest.size(), inline_run.latest.size());
  for (const auto& [id, want] : inline_run.latest) {
    const KeyframeSnapshot& s = latest.at(id);
    EXPECT_EQ(s.revision, want.revision) << "keyframe " << id;
    EXPECT_EQ(s.is_final, want.is_final) << "keyframe " << id;
    EXPECT_TRUE(s.T_world_cam.Matrix() == want.T_world_cam.Matrix()) << "keyframe " << id;
    EXPECT_TRUE(SameMat(s.idepth, want.idepth)) << "keyframe " << id;
    EXPECT_TRUE(SameMat(s.variance, want.variance)) << "keyframe " << id;
  }
  const MappingCounts c = slam.mapping_counts();
  EXPECT_EQ(c.skipped_behind, 0);
  EXPECT_EQ(c.stale, 0);
  EXPECT_EQ(c.keyframes, inline_run.keyframes - 1);  // the first is made by the two-view start
}

// The mapping thread is held inside its first update; tracking goes on against the keyframe it
// has, every frame gets a pose, and once released mapping skips to the newest frames.
TEST(MappingThreadTest, TrackingDoesNotWaitForABlockedMappingThread) {
  const auto& seq = CorridorSequence(320, 240, kFrames, kLength);
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  const auto inline_run = RunSequence(seq, o, 5);
  int first_ok = -1;
  for (int i = 0; i < kFrames && first_ok < 0; ++i)
    if (inline_run.results[i].state == TrackingState::kOk) first_ok = i;
  ASSERT_GE(first_ok, 0);

  LsdSlam slam(o, testing::ToIntrinsics(seq.k), 5);
  std::mutex m;
  std::condition_variable cv;
  bool held = false, release = false;
  Collected got;
  int updates = 0;  // mapping thread only
  slam.StartMappingThread([&](MapUpdate u) {
    if (++updates == 1) {  // the two-view start's map goes through
      got.Add(u);
      return;
    }
    std::unique_lock<std::mutex> lock(m);
    held = true;
    cv.notify_all();
    cv.wait(lock, [&] { return release; });
    lock.unlock();
    got.Add(u);
  });
  std::vector<int> asked;  // frames that asked for a keyframe
  const auto track = [&](int i) {
    const TrackResult r = slam.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
    if (r.is_new_keyframe) asked.push_back(i);
    return r;
  };
  int i = 0;
  for (; i <= first_ok; ++i) track(i);
  slam.WaitUntilMapped();  // the two-view start's map
  // The first tracked frame's depth update reaches the callback and holds the thread there.
  const int blocked_from = i;
  for (; i < blocked_from + 2; ++i) EXPECT_TRUE(track(i).pose_valid) << "frame " << i;
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return held; });
  }
  const int held_at = i;
  int valid = 0;
  constexpr int kWhileHeld = 12;
  for (; i < held_at + kWhileHeld; ++i) {
    const TrackResult r = track(i);
    valid += r.pose_valid;
    if (r.pose_valid) {
      // Within a few centimetres of the inline pose (same keyframe, no depth updates meanwhile).
      const Vec3 d = r.T_world_cam.translation() - inline_run.results[i].T_world_cam.translation();
      EXPECT_LT(d.norm(), 0.05 * inline_run.results[i].T_world_cam.translation().norm() + 0.05)
          << "frame " << i;
    }
  }
  EXPECT_EQ(valid, kWhileHeld);
  {
    std::lock_guard<std::mutex> lock(m);
    release = true;
  }
  cv.notify_all();
  for (; i < kFrames; ++i) track(i);
  slam.StopMappingThread();
  const MappingCounts c = slam.mapping_counts();
  EXPECT_GE(c.skipped_behind + c.stale, kWhileHeld - 2);
  EXPECT_GE(c.keyframes, 1);
  // No keyframe lost behind the held thread: each request became a keyframe of its frame.
  ASSERT_FALSE(asked.empty());
  EXPECT_EQ(c.keyframes, static_cast<int64_t>(asked.size()));
  for (int f : asked) {
    bool made = false;
    for (const auto& s : got.snapshots) made |= s.seq == f && s.revision == 0;
    EXPECT_TRUE(made) << "no keyframe from frame " << f;
  }
  std::map<int, int> revision;
  for (const auto& s : got.snapshots) {
    auto it = revision.find(s.id);
    if (it != revision.end()) {
      EXPECT_GT(s.revision, it->second) << "keyframe " << s.id;
    }
    revision[s.id] = s.revision;
  }
  EXPECT_GE(revision.size(), 2u);
}

TEST(MappingThreadTest, ProcessAndMapRefuseWhileTheThreadRuns) {
  const auto& seq = CorridorSequence(320, 240, kFrames, kLength);
  LsdSlam slam(LsdOptions(), testing::ToIntrinsics(seq.k), 1);
  slam.StartMappingThread(nullptr);
  EXPECT_THROW(slam.Process(seq.view(0).grey, 0, 0), std::logic_error);
  TrackResult r = slam.Track(seq.view(0).grey, 0, 0);
  EXPECT_THROW(slam.Map(&r), std::logic_error);
  EXPECT_THROW(slam.StartMappingThread(nullptr), std::logic_error);
  slam.StopMappingThread();
  EXPECT_NO_THROW(slam.Process(seq.view(1).grey, 1, 1));
}

}  // namespace
}  // namespace trailscope::depth_lsd
