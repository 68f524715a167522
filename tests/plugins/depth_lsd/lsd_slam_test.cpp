#include "trailscope/depth_lsd/lsd_slam.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>

#include "flight_runner.h"

namespace trailscope::depth_lsd {
namespace {

using testing::CorridorSequence;
using testing::RunSequence;

constexpr int kFrames = 120;
constexpr double kLength = 2.4;  // metres down the corridor

struct FlightReport {
  testing::RunOutput run;
  eval::AteResult al;
  testing::DepthAccuracy depth;
};

FlightReport Fly(const LsdOptions& o, const char* name) {
  const auto& seq = CorridorSequence(320, 240, kFrames, kLength);
  FlightReport f;
  f.run = RunSequence(seq, o, 42);
  f.al = testing::Ate(seq, f.run);
  f.depth = testing::KeyframeDepthAccuracy(seq, f.run, f.al);
  int initializing = 0;
  StageTimings sum;
  for (const auto& r : f.run.results) {
    initializing += r.state == TrackingState::kInitializing;
    sum.tracking_ms += r.timings.tracking_ms, sum.depth_update_ms += r.timings.depth_update_ms;
    sum.keyframe_ms += r.timings.keyframe_ms, sum.total_ms += r.timings.total_ms;
  }
  const double n = static_cast<double>(f.run.results.size());
  std::printf(
      "[%s] frames %zu, lost %d, initializing %d, keyframes %d\n"
      "[%s] ATE %.4f m on path %.3f m = %.3f%%; keyframe idepth median rel err %.4f (per-keyframe "
      "scale), %.4f (trajectory scale); coverage %.3f of the image over %d keyframes\n"
      "[%s] mean ms/frame (shared machine, not a benchmark): tracking %.2f depth %.2f keyframe "
      "%.2f "
      "total %.2f\n",
      name, f.run.results.size(), f.run.lost, initializing, f.run.keyframes, name, f.al.error.rmse,
      f.al.gt_path_length, 100 * f.al.rmse_fraction_of_path, f.depth.median_rel_error_per_kf_scale,
      f.depth.median_rel_error_global_scale, f.depth.mean_coverage, f.depth.keyframes, name,
      sum.tracking_ms / n, sum.depth_update_ms / n, sum.keyframe_ms / n, sum.total_ms / n);
  if (std::getenv("LSD_TEST_VERBOSE")) {
    for (const auto& r : f.run.results) {
      if (!r.pose_valid) continue;
      const Vec3 e =
          f.al.alignment.Apply(r.T_world_cam.translation()) - seq.poses[r.seq].translation();
      std::printf("%3d %s kf %d err %.4f good %.3f usage %.3f\n", r.seq, ToString(r.state),
                  r.keyframe_id, e.norm(), r.residuals.good_ratio(), r.residuals.usage());
    }
  }
  return f;
}

void ExpectCommon(const FlightReport& f) {
  EXPECT_EQ(f.run.lost, 0);
  ASSERT_TRUE(f.al.valid);
  EXPECT_GE(f.run.keyframes, 3);
  EXPECT_GE(f.depth.mean_coverage, 0.20);
  EXPECT_TRUE(f.run.revisions_monotonic);
  EXPECT_TRUE(f.run.final_never_changed);
  int finals = 0;
  for (const auto& [id, s] : f.run.latest) finals += s.is_final;
  EXPECT_GE(finals, 1);
}

// Two-view initialisation: the brief's targets (ATE ≤ 2% of the path, depth ≤ 10%, coverage ≥ 20%).
TEST(LsdSlamTest, CorridorFlightTwoViewInitMeetsTargets) {
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  const FlightReport f = Fly(o, "two-view");
  ExpectCommon(f);
  EXPECT_LE(f.al.rmse_fraction_of_path, 0.02);
  EXPECT_LE(f.depth.median_rel_error_per_kf_scale, 0.10);
  EXPECT_LE(f.depth.median_rel_error_global_scale, 0.10);
}

// Random initial depth (LSD-SLAM's way, the default): the poses of the first frames are poor
// until the depth converges, which costs scale consistency; margins are looser (see report).
TEST(LsdSlamTest, CorridorFlightRandomInitTracksAndMaps) {
  LsdOptions o;
  const FlightReport f = Fly(o, "random");
  ExpectCommon(f);
  EXPECT_LE(f.al.rmse_fraction_of_path, 0.05);
  EXPECT_LE(f.depth.median_rel_error_per_kf_scale, 0.10);
  EXPECT_LE(f.depth.median_rel_error_global_scale, 0.15);
}

bool SamePose(const TrackResult& a, const TrackResult& b) {
  return a.state == b.state && a.pose_valid == b.pose_valid &&
         a.is_new_keyframe == b.is_new_keyframe && a.keyframe_id == b.keyframe_id &&
         a.T_world_cam.Matrix() == b.T_world_cam.Matrix();
}

bool SameSnapshot(const KeyframeSnapshot& a, const KeyframeSnapshot& b) {
  auto same_mat = [](const cv::Mat& x, const cv::Mat& y) {
    return x.size() == y.size() && std::memcmp(x.data, y.data, x.total() * x.elemSize()) == 0;
  };
  return a.id == b.id && a.revision == b.revision && a.is_final == b.is_final &&
         a.T_world_cam.Matrix() == b.T_world_cam.Matrix() && same_mat(a.idepth, b.idepth) &&
         same_mat(a.variance, b.variance);
}

constexpr int kShort = 40;

TEST(LsdSlamTest, SameSeedGivesBitIdenticalOutputDifferentSeedDiffers) {
  const auto& seq = CorridorSequence(320, 240, kFrames, kLength);
  const LsdOptions o;  // random initialisation: the seed matters
  const auto a = RunSequence(seq, o, 7, kShort), b = RunSequence(seq, o, 7, kShort),
             c = RunSequence(seq, o, 8, kShort);
  ASSERT_EQ(a.results.size(), b.results.size());
  bool all_same = true, any_diff = false;
  for (size_t i = 0; i < a.results.size(); ++i) {
    all_same &= SamePose(a.results[i], b.results[i]);
    any_diff |= !SamePose(a.results[i], c.results[i]);
  }
  EXPECT_TRUE(all_same);
  EXPECT_TRUE(any_diff);
  ASSERT_EQ(a.latest.size(), b.latest.size());
  for (const auto& [id, s] : a.latest)
    EXPECT_TRUE(SameSnapshot(s, b.latest.at(id))) << "keyframe " << id;
}

TEST(LsdSlamTest, TwoInterleavedInstancesMatchSeparateRuns) {
  const auto& seq = CorridorSequence(320, 240, kFrames, kLength);
  LsdOptions o1, o2;
  o2.initialization = Initialization::kTwoView;
  o2.stereo.min_use_grad = 5;  // a different configuration in the same process
  const auto alone1 = RunSequence(seq, o1, 11, kShort), alone2 = RunSequence(seq, o2, 12, kShort);
  LsdSlam s1(o1, testing::ToIntrinsics(seq.k), 11), s2(o2, testing::ToIntrinsics(seq.k), 12);
  for (int i = 0; i < kShort; ++i) {
    const TrackResult r1 = s1.Process(seq.view(i).grey, i, i);
    const TrackResult r2 = s2.Process(seq.view(i).grey, i, i);
    EXPECT_TRUE(SamePose(r1, alone1.results[i])) << "instance 1, frame " << i;
    EXPECT_TRUE(SamePose(r2, alone2.results[i])) << "instance 2, frame " << i;
  }
  for (int id : s1.KeyframeIds()) EXPECT_TRUE(SameSnapshot(s1.Snapshot(id), alone1.latest.at(id)));
}

TEST(LsdSlamTest, SeparateTrackAndMapCallsEqualProcess) {
  const auto& seq = CorridorSequence(320, 240, kFrames, kLength);
  const LsdOptions o;
  const auto inline_run = RunSequence(seq, o, 3, kShort);
  LsdSlam s(o, testing::ToIntrinsics(seq.k), 3);
  for (int i = 0; i < kShort; ++i) {
    TrackResult r = s.Track(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
    s.Map(&r);  // a mapping thread would run this between frames in replay
    EXPECT_TRUE(SamePose(r, inline_run.results[i])) << "frame " << i;
    EXPECT_EQ(r.changed_keyframes, inline_run.results[i].changed_keyframes);
  }
}

TEST(LsdSlamTest, Flight640x480Tracks) {
  const auto& seq = CorridorSequence(640, 480, 30, 0.6);
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  const auto run = RunSequence(seq, o, 1);
  const eval::AteResult al = testing::Ate(seq, run);
  const testing::DepthAccuracy da = testing::KeyframeDepthAccuracy(seq, run, al);
  std::printf(
      "640x480: lost %d, keyframes %d, ATE %.3f%% of %.3f m, depth err %.4f, coverage %.3f\n",
      run.lost, run.keyframes, 100 * al.rmse_fraction_of_path, al.gt_path_length,
      da.median_rel_error_per_kf_scale, da.mean_coverage);
  EXPECT_EQ(run.lost, 0);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.rmse_fraction_of_path, 0.02);
  int valid = 0;
  for (const auto& r : run.results) valid += r.pose_valid;
  EXPECT_GE(valid, 15);
}

}  // namespace
}  // namespace trailscope::depth_lsd
