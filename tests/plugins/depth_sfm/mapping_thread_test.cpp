// SparseSfm's mapping thread (--realtime): waited for after every frame it gives the inline
// results; held, it does not hold tracking back, and no keyframe is lost behind it.
#include <gtest/gtest.h>

#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>

#include "synthetic_flight.h"
#include "trailscope/depth_sfm/sparse_sfm.h"
#include "trailscope/eval/absolute_trajectory_error.h"

namespace trailscope::depth_sfm {
namespace {

constexpr int kFrames = 120;
constexpr uint64_t kSeed = 7;

const std::vector<Eigen::Isometry3d>& Poses() {
  static const std::vector<Eigen::Isometry3d> p = testing::CorridorFlight(kFrames);
  return p;
}
const std::vector<cv::Mat>& Images() {
  static const std::vector<cv::Mat> frames = testing::RenderFlightGrey(Poses());
  return frames;
}

struct RunLog {
  std::vector<FrameResult> frames;
  std::vector<KeyframeSnapshot> all;  // in emission order
};

void Record(RunLog* log, FrameResult r) {
  for (KeyframeSnapshot& k : r.keyframes) log->all.push_back(std::move(k));
  r.keyframes.clear();
  log->frames.push_back(std::move(r));
}

RunLog Inline() {
  SparseSfm sfm(SfmOptions(), testing::IntrinsicsOf(testing::Pinhole()), kSeed);
  RunLog log;
  for (int i = 0; i < kFrames; ++i) Record(&log, sfm.Process(Images()[i], i * 20000000LL, i));
  for (KeyframeSnapshot& k : sfm.Finish()) log.all.push_back(std::move(k));
  return log;
}

bool SameMat(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  return std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;  // NaN-safe
}

// Revisions 0, 1, 2, ... per keyframe, none after the final one, every keyframe final; each frame
// that made a keyframe has its revision 0.
void ExpectKeyframeContract(const RunLog& log) {
  std::map<int64_t, int> last;
  std::map<int64_t, bool> finalised;
  std::map<int, bool> first_of_seq;
  for (const KeyframeSnapshot& k : log.all) {
    auto it = last.find(k.id);
    EXPECT_EQ(k.revision, it == last.end() ? 0 : it->second + 1) << "keyframe " << k.id;
    EXPECT_FALSE(finalised[k.id]) << "revision after final, keyframe " << k.id;
    last[k.id] = k.revision;
    finalised[k.id] = k.final;
    if (k.revision == 0) first_of_seq[k.seq] = true;
  }
  for (const auto& [id, f] : finalised) EXPECT_TRUE(f) << "keyframe " << id << " never final";
  int made = 0;
  for (const FrameResult& r : log.frames) {
    if (!r.is_new_keyframe) continue;
    ++made;
    EXPECT_TRUE(first_of_seq.count(r.seq)) << "no keyframe from frame " << r.seq;
  }
  EXPECT_GE(made, 5);
}

double AteFraction(const RunLog& log) {
  std::vector<Eigen::Vector3d> est, gt;
  for (const FrameResult& r : log.frames)
    if (r.pose_valid) {
      est.push_back(r.T_world_cam.t);
      gt.push_back(Poses()[r.seq].translation());
    }
  const eval::AteResult a = eval::AteOfPositions(est, gt);
  EXPECT_TRUE(a.valid);
  return a.error.rmse / a.gt_path_length;
}

TEST(SfmMappingThread, AThreadWaitedForAfterEveryFrameGivesTheInlineResults) {
  const RunLog ref = Inline();
  SparseSfm sfm(SfmOptions(), testing::IntrinsicsOf(testing::Pinhole()), kSeed);
  sfm.StartMappingThread();
  RunLog got;
  for (int i = 0; i < kFrames; ++i) {
    Record(&got, sfm.Process(Images()[i], i * 20000000LL, i));
    sfm.WaitUntilMapped();
  }
  for (KeyframeSnapshot& k : sfm.Finish()) got.all.push_back(std::move(k));

  ASSERT_EQ(got.frames.size(), ref.frames.size());
  int keyframes = 0;
  for (int i = 0; i < kFrames; ++i) {
    const FrameResult &a = ref.frames[i], &b = got.frames[i];
    ASSERT_EQ(a.state, b.state) << "frame " << i;
    ASSERT_EQ(a.is_new_keyframe, b.is_new_keyframe) << "frame " << i;
    ASSERT_EQ(a.pose_valid, b.pose_valid) << "frame " << i;
    if (b.is_new_keyframe) {
      // Tracking's pose; inline returns the keyframe's after bundle adjustment.
      ++keyframes;
      EXPECT_LT((a.T_world_cam.t - b.T_world_cam.t).norm(), 0.02) << "frame " << i;
      continue;
    }
    ASSERT_EQ(a.T_world_cam.t, b.T_world_cam.t) << "frame " << i;
    ASSERT_EQ(a.T_world_cam.q.coeffs(), b.T_world_cam.q.coeffs()) << "frame " << i;
  }
  ASSERT_EQ(got.all.size(), ref.all.size());
  for (size_t i = 0; i < ref.all.size(); ++i) {
    const KeyframeSnapshot &a = ref.all[i], &b = got.all[i];
    ASSERT_EQ(a.id, b.id) << i;
    ASSERT_EQ(a.revision, b.revision) << "keyframe " << a.id;
    ASSERT_EQ(a.final, b.final) << "keyframe " << a.id;
    ASSERT_EQ(a.T_world_cam.t, b.T_world_cam.t) << "keyframe " << a.id;
    ASSERT_TRUE(SameMat(a.inverse_depth, b.inverse_depth)) << "keyframe " << a.id;
    ASSERT_TRUE(SameMat(a.variance, b.variance)) << "keyframe " << a.id;
    ASSERT_TRUE(SameMat(a.grey, b.grey)) << "keyframe " << a.id;
  }
  const MappingCounts c = sfm.mapping_counts();
  EXPECT_EQ(c.jobs, keyframes);
  EXPECT_EQ(c.deferred, 0);
  ExpectKeyframeContract(got);
}

// The thread is held inside its third job; tracking goes on against the map it has (every frame
// posed, close to the inline poses), keyframes wait, and once released every keyframe made comes
// out with all its revisions.
TEST(SfmMappingThread, TrackingDoesNotWaitForAHeldThread) {
  const RunLog ref = Inline();
  std::mutex m;
  std::condition_variable cv;
  bool held = false, release = false;
  int jobs = 0;  // mapping thread only
  SparseSfm sfm(SfmOptions(), testing::IntrinsicsOf(testing::Pinhole()), kSeed);
  sfm.StartMappingThread([&] {
    if (++jobs != 3) return;
    std::unique_lock<std::mutex> lock(m);
    held = true;
    cv.notify_all();
    cv.wait(lock, [&] { return release; });
  });
  RunLog got;
  int i = 0;
  // The first two jobs go through (waited for); the frame that hands over the third stops here.
  for (; i < kFrames && sfm.mapping_counts().jobs < 3; ++i) {
    Record(&got, sfm.Process(Images()[i], i * 20000000LL, i));
    if (sfm.mapping_counts().jobs < 3) sfm.WaitUntilMapped();
  }
  ASSERT_EQ(sfm.mapping_counts().jobs, 3) << "fewer than three keyframes";
  {
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return held; });
  }
  constexpr int kWhileHeld = 30;
  ASSERT_LT(i + kWhileHeld, kFrames);
  const int held_from = i;
  for (; i < held_from + kWhileHeld; ++i) {
    Record(&got, sfm.Process(Images()[i], i * 20000000LL, i));
    const FrameResult& r = got.frames.back();
    EXPECT_TRUE(r.pose_valid) << "frame " << i;
    EXPECT_FALSE(r.is_new_keyframe) << "frame " << i;
    const Eigen::Vector3d d = r.T_world_cam.t - ref.frames[i].T_world_cam.t;
    EXPECT_LT(d.norm(), 0.05 * ref.frames[i].T_world_cam.t.norm() + 0.05) << "frame " << i;
  }
  EXPECT_GE(sfm.mapping_counts().deferred, 1) << "no keyframe asked for in " << kWhileHeld;
  {
    std::lock_guard<std::mutex> lock(m);
    release = true;
  }
  cv.notify_all();
  for (; i < kFrames; ++i) Record(&got, sfm.Process(Images()[i], i * 20000000LL, i));
  for (KeyframeSnapshot& k : sfm.Finish()) got.all.push_back(std::move(k));
  ExpectKeyframeContract(got);
  EXPECT_LE(AteFraction(got), 0.02);
  EXPECT_LE(AteFraction(ref), 0.02);
}

TEST(SfmMappingThread, StartsOnceStopsAndGoesOnInline) {
  SparseSfm sfm(SfmOptions(), testing::IntrinsicsOf(testing::Pinhole()), kSeed);
  sfm.StartMappingThread();
  EXPECT_THROW(sfm.StartMappingThread(), std::logic_error);
  RunLog got;
  for (int i = 0; i < 40; ++i) Record(&got, sfm.Process(Images()[i], i * 20000000LL, i));
  sfm.StopMappingThread();
  for (int i = 40; i < 60; ++i) Record(&got, sfm.Process(Images()[i], i * 20000000LL, i));
  for (KeyframeSnapshot& k : sfm.Finish()) got.all.push_back(std::move(k));
  int ok = 0;
  for (const FrameResult& r : got.frames) ok += r.pose_valid;
  EXPECT_GE(ok, 40);
  ExpectKeyframeContract(got);
}

}  // namespace
}  // namespace trailscope::depth_sfm
