#include "depth_lsd/lsd_slam.h"

#include <gtest/gtest.h>

#include <chrono>

#include "flight_runner.h"

namespace trailscope::lsd {
namespace {

using testing::CorridorSequence;
using testing::RunSequence;

constexpr int kFrames = 120;
constexpr double kLength = 2.4;  // metres down the corridor

struct FlightReport {
  testing::RunOutput run;
  TrajectoryAlignment al;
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
  std::printf("[%s] frames %zu, lost %d, initializing %d, keyframes %d\n"
              "[%s] ATE %.4f m on path %.3f m = %.3f%%; keyframe idepth median rel err %.4f (per-keyframe "
              "scale), %.4f (trajectory scale); coverage %.3f of the image over %d keyframes\n"
              "[%s] mean ms/frame (shared machine, not a benchmark): tracking %.2f depth %.2f keyframe %.2f "
              "total %.2f\n",
              name, f.run.results.size(), f.run.lost, initializing, f.run.keyframes, name, f.al.ate_rmse,
              f.al.path_length, 100 * f.al.ate_fraction(), f.depth.median_rel_error_per_kf_scale,
              f.depth.median_rel_error_global_scale, f.depth.mean_coverage, f.depth.keyframes, name,
              sum.tracking_ms / n, sum.depth_update_ms / n, sum.keyframe_ms / n, sum.total_ms / n);
  if (std::getenv("LSD_TEST_VERBOSE")) {
    for (const auto& r : f.run.results) {
      if (!r.pose_valid) continue;
      const Vec3 e = f.al.S_gt_est * r.T_world_cam.translation() - seq.poses[r.seq].translation();
      std::printf("%3d %s kf %d err %.4f good %.3f usage %.3f\n", r.seq, ToString(r.state), r.keyframe_id,
                  e.norm(), r.residuals.good_ratio(), r.residuals.usage());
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
  EXPECT_LE(f.al.ate_fraction(), 0.02);
  EXPECT_LE(f.depth.median_rel_error_per_kf_scale, 0.10);
  EXPECT_LE(f.depth.median_rel_error_global_scale, 0.10);
}

// Random initial depth (LSD-SLAM's way, the default): the poses of the first frames are poor
// until the depth converges, which costs scale consistency; margins are looser (see report).
TEST(LsdSlamTest, CorridorFlightRandomInitTracksAndMaps) {
  LsdOptions o;
  const FlightReport f = Fly(o, "random");
  ExpectCommon(f);
  EXPECT_LE(f.al.ate_fraction(), 0.05);
  EXPECT_LE(f.depth.median_rel_error_per_kf_scale, 0.10);
  EXPECT_LE(f.depth.median_rel_error_global_scale, 0.15);
}

}  // namespace
}  // namespace trailscope::lsd
