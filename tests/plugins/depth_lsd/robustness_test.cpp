// Robustness of LsdSlam: pure rotation, fast motion, blank/dark frames, a dropped frame, a repeated
// frame, bad input. No crash; `lost` when it is; recovery once the motion is trackable again.
#include <gtest/gtest.h>

#include "flight_runner.h"
#include "trailscope/depth_lsd/lsd_slam.h"

namespace trailscope::depth_lsd {
namespace {

using testing::CorridorSequence;
using testing::ToIntrinsics;

constexpr int kFrames = 120;
constexpr double kLength = 2.4;

const testing::Sequence& Flight() { return CorridorSequence(320, 240, kFrames, kLength); }

LsdOptions TwoView() {
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  return o;
}

TEST(RobustnessTest, PureRotationKeepsTracking) {
  const auto& f = Flight();
  // 30 frames of the flight to initialise, then rotate in place (yaw 0.6°/frame) for 40 frames.
  std::vector<Eigen::Isometry3d> poses(f.poses.begin(), f.poses.begin() + 30);
  const Eigen::Isometry3d base = poses.back();
  for (int i = 1; i <= 40; ++i) {
    Eigen::Isometry3d T = base;
    T.linear() =
        base.linear() * Eigen::AngleAxisd(0.0105 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
    poses.push_back(T);
  }
  const auto scene = ts::make_corridor_scene(7, 512);
  LsdSlam slam(TwoView(), ToIntrinsics(f.k), 1);
  int lost = 0, ok = 0;
  double max_rot_err = 0;
  Sim3 at30;  // estimated pose when the rotation starts
  for (size_t i = 0; i < poses.size(); ++i) {
    const cv::Mat img = i < 30 ? f.view(i).grey : ts::render_rects(scene, f.k, poses[i]).grey;
    const TrackResult r =
        slam.Process(img, static_cast<int64_t>(i) * 33333333, static_cast<int>(i));
    if (r.state == TrackingState::kLost) ++lost;
    if (r.state == TrackingState::kOk) ++ok;
    if (i >= 30 && r.pose_valid) {
      // Relative rotation since frame 30 (monocular world differs from GT only by a similarity).
      if (i == 30) at30 = r.T_world_cam;
      const Eigen::Quaterniond est_rel = at30.quaternion().conjugate() * r.T_world_cam.quaternion();
      const Eigen::Quaterniond gt_rel(
          Eigen::Matrix3d(poses[30].linear().transpose() * poses[i].linear()));
      max_rot_err = std::max(max_rot_err, est_rel.angularDistance(gt_rel) * 180.0 / M_PI);
    }
  }
  std::printf("pure rotation: ok %d lost %d of %zu, max relative rotation error %.3f deg\n", ok,
              lost, poses.size(), max_rot_err);
  EXPECT_EQ(lost, 0);
  EXPECT_LT(max_rot_err, 1.0);
}

TEST(RobustnessTest, BlankAndDarkFramesAreLostThenRecovered) {
  const auto& f = Flight();
  LsdSlam slam(TwoView(), ToIntrinsics(f.k), 2);
  const cv::Mat black(f.k.height, f.k.width, CV_8U, cv::Scalar(0));
  const cv::Mat grey(f.k.height, f.k.width, CV_8U, cv::Scalar(128));
  std::vector<TrackResult> rs;
  int seq = 0;
  for (int i = 0; i < 50; ++i) rs.push_back(slam.Process(f.view(i).grey, 0, seq++));
  EXPECT_EQ(rs.back().state, TrackingState::kOk);
  // Blank frames, then dark frames (10% brightness): no photometric match possible.
  for (int k = 0; k < 3; ++k) rs.push_back(slam.Process(black, 0, seq++));
  for (int k = 0; k < 2; ++k) rs.push_back(slam.Process(grey, 0, seq++));
  for (int k = 0; k < 2; ++k) rs.push_back(slam.Process(f.view(50).grey * 0.1, 0, seq++));
  for (size_t k = 50; k < rs.size(); ++k) {
    EXPECT_EQ(rs[k].state, TrackingState::kLost) << "frame " << k;
    EXPECT_FALSE(rs[k].pose_valid);
  }
  // The flight resumes where it was (a few frames further): relocalisation, then tracking.
  int first_ok = -1;
  for (int i = 52; i < 70; ++i) {
    const TrackResult r = slam.Process(f.view(i).grey, 0, seq++);
    if (r.state == TrackingState::kOk && first_ok < 0) first_ok = i;
    if (first_ok >= 0) {
      EXPECT_EQ(r.state, TrackingState::kOk) << "frame " << i;
    }
  }
  EXPECT_GE(first_ok, 52);
  EXPECT_LE(first_ok, 54);
}

TEST(RobustnessTest, DroppedAndRepeatedFramesKeepTracking) {
  const auto& f = Flight();
  LsdSlam slam(TwoView(), ToIntrinsics(f.k), 3);
  std::vector<int> order;
  for (int i = 0; i < 60; ++i) {
    if (i == 40) continue;  // dropped frame
    order.push_back(i);
    if (i == 45) order.push_back(i);  // repeated frame
  }
  std::vector<Vec3> est, gt;
  Sim3 prev;
  int lost = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const int i = order[k];
    const TrackResult r = slam.Process(f.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
    lost += r.state == TrackingState::kLost;
    if (k > 0 && order[k - 1] == i) {
      // Same image twice: same pose up to the tracker's convergence tolerance.
      EXPECT_LT((r.T_world_cam.translation() - prev.translation()).norm(), 2e-3 * prev.scale());
    }
    if (r.pose_valid)
      est.push_back(r.T_world_cam.translation()), gt.push_back(f.poses[i].translation());
    prev = r.T_world_cam;
  }
  EXPECT_EQ(lost, 0);
  const eval::AteResult al = eval::AteOfPositions(est, gt);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.rmse_fraction_of_path, 0.02);
}

TEST(RobustnessTest, FastMotionIsLostOrTrackedAndRecovers) {
  const auto& f = Flight();
  LsdSlam slam(TwoView(), ToIntrinsics(f.k), 4);
  int seq = 0;
  std::vector<Vec3> est, gt;
  for (int i = 0; i < 40; ++i) {
    const TrackResult r = slam.Process(f.view(i).grey, 0, seq++);
    if (r.pose_valid)
      est.push_back(r.T_world_cam.translation()), gt.push_back(f.poses[i].translation());
  }
  const eval::AteResult al = eval::AteOfPositions(est, gt);
  ASSERT_TRUE(al.valid);
  // Jump 25 frames ahead (0.5 m, far beyond the tracker's basin at this depth): must not report
  // `ok` with a wrong pose; either lost, or ok with a pose near the truth.
  const TrackResult jump = slam.Process(f.view(65).grey, 0, seq++);
  int lost = jump.state == TrackingState::kLost;
  if (jump.state == TrackingState::kOk) {
    const double err =
        (al.alignment.Apply(jump.T_world_cam.translation()) - f.poses[65].translation()).norm();
    std::printf("fast motion: jump tracked, position error %.4f m\n", err);
    EXPECT_LT(err, 0.05);
  }
  // Then a faster-than-usual but trackable flight (every 3rd frame).
  int ok_after = 0;
  for (int i = 68; i < 110; i += 3) {
    const TrackResult r = slam.Process(f.view(i).grey, 0, seq++);
    lost += r.state == TrackingState::kLost;
    ok_after += r.state == TrackingState::kOk;
  }
  std::printf("fast motion: jump state %s, lost %d, ok afterwards %d of 14\n", ToString(jump.state),
              lost, ok_after);
  EXPECT_GE(ok_after, 10);
}

TEST(RobustnessTest, BadInputThrowsInvalidArgument) {
  const auto& f = Flight();
  PinholeCamera K = ToIntrinsics(f.k);
  LsdSlam slam(LsdOptions(), K, 5);
  EXPECT_THROW(slam.Process(cv::Mat(100, 100, CV_8U, cv::Scalar(0)), 0, 0), std::invalid_argument);
  EXPECT_THROW(slam.Process(cv::Mat(), 0, 0), std::invalid_argument);
  PinholeCamera bad = K;
  bad.width = 10;  // any size of at least 16x16 works (image_size_test.cpp); smaller cannot
  EXPECT_THROW(LsdSlam(LsdOptions(), bad, 1), std::invalid_argument);
  bad = K;
  bad.fx = 0;
  EXPECT_THROW(LsdSlam(LsdOptions(), bad, 1), std::invalid_argument);
  LsdOptions o;
  o.tracker.finest_level = 5;
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_FALSE(err.empty());
  EXPECT_THROW(LsdSlam(o, K, 1), std::invalid_argument);
  EXPECT_TRUE(LsdOptions().IsValid(&err)) << err;
}

}  // namespace
}  // namespace trailscope::depth_lsd
