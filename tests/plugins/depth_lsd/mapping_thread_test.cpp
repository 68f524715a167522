// LsdSlam with mapping on a thread of its own (realtime): a mapping thread that keeps up gives the
// inline results bit for bit; tracking never waits for mapping; what mapping falls behind on it
// skips, and keyframes still come out in revision order.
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
  for (int i = 0; i < kFrames; ++i) {
    const TrackResult r = slam.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
    for (int id : r.changed_keyframes) latest[id] = slam.Snapshot(id);  // the initialising frame
    slam.WaitUntilMapped();
    const TrackResult& want = inline_run.results[i];
    ASSERT_EQ(r.pose_valid, want.pose_valid) << "frame " << i;
    EXPECT_EQ(r.state, want.state) << "frame " << i;
    EXPECT_EQ(r.is_new_keyframe, want.is_new_keyframe) << "frame " << i;
    EXPECT_TRUE(r.T_world_cam.Matrix() == want.T_world_cam.Matrix()) << "frame " << i;
  }
  slam.StopMappingThread();
  for (const auto& s : got.snapshots) {
    auto it = latest.find(s.id);
    if (it != latest.end()) EXPECT_GT(s.revision, it->second.revision) << "keyframe " << s.id;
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
  slam.StartMappingThread([&](MapUpdate u) {
    std::unique_lock<std::mutex> lock(m);
    held = true;
    cv.notify_all();
    cv.wait(lock, [&] { return release; });
    lock.unlock();
    got.Add(u);
  });
  int i = 0;
  for (; i <= first_ok; ++i) slam.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
  // The first tracked frame's depth update reaches the callback and holds the thread there.
  const int blocked_from = i;
  for (; i < blocked_from + 2; ++i)
    slam.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return held; });
  }
  const int held_at = i;
  int valid = 0;
  constexpr int kWhileHeld = 12;
  for (; i < held_at + kWhileHeld; ++i) {
    const TrackResult r = slam.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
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
  for (; i < kFrames; ++i) slam.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
  slam.StopMappingThread();
  const MappingCounts c = slam.mapping_counts();
  EXPECT_GE(c.skipped_behind + c.stale, kWhileHeld - 2);
  EXPECT_GE(c.keyframes, 1);
  std::map<int, int> revision;
  for (const auto& s : got.snapshots) {
    auto it = revision.find(s.id);
    if (it != revision.end()) EXPECT_GT(s.revision, it->second) << "keyframe " << s.id;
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
