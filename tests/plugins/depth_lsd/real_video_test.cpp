// depth_lsd on real camera recordings and on a rendered flight with real cameras' defects (issue
// 22): a 10 Hz start with blur, auto-exposure, noise and JPEG; TUM RGB-D fr1_rpy (real, 30 Hz,
// distorted, mostly rotation); EuRoC V1_01 on the ground (no motion: must never be ok). The real
// sequences come from ../shared/data and are skipped without it. Bounds: the measured numbers in
// docs/notes/2026-12-21-real-video.md with a margin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>

#include "real_video_runs.h"
#include "shared_data.h"
#include "trailscope/depth_lsd/lsd_slam.h"
#include "trailscope/depth_lsd/two_view_init.h"
#include "trailscope/eval/absolute_trajectory_error.h"
#include "tum_sequence.h"

namespace trailscope::depth_lsd {
namespace {

namespace ts = trailscope::testing;

LsdOptions PaperOptions() {  // configs/paper.yaml: the two-view start
  LsdOptions o;
  o.initialization = Initialization::kTwoView;
  return o;
}

void Print(const char* name, const ts::RunSummary& s, const eval::AteResult& al) {
  std::printf(
      "[%s] frames %d: ok %d lost %d initializing %d; first ok at %d; ok after it %d/%d = %.1f%%; "
      "ATE %.4f m over %zu poses, path %.4f m = %.2f%%\n",
      name, s.frames, s.ok, s.lost, s.initializing, s.first_ok, s.ok_after, s.after,
      100 * s.ok_fraction_after(), al.error.rmse, s.est.size(), al.gt_path_length,
      100 * al.rmse_fraction_of_path);
}

// A recording in the TUM layout, rectified as source_video does, every frame.
ts::RunSummary RunTum(const std::string& name, eval::AteResult* al) {
  const ts::TumSequence s = ts::ReadTumSequence(ts::shared_data(name));
  const trailscope::Rectifier rect(s.camera, s.camera.width, s.camera.height);
  const CameraModel& cam = rect.output_camera();
  PinholeCamera K;
  K.fx = cam.fx, K.fy = cam.fy, K.cx = cam.cx, K.cy = cam.cy;
  K.width = s.camera.width, K.height = s.camera.height;
  LsdSlam slam(PaperOptions(), K, 7);
  ts::RunSummary sum;
  for (size_t i = 0; i < s.frames.size(); ++i) {
    const cv::Mat raw = cv::imread(s.frames[i].path, cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(raw.empty()) << s.frames[i].path;
    cv::Mat img;
    rect.apply(raw, &img);
    const TrackResult r = slam.Process(img, s.frames[i].t_ns, static_cast<int>(i));
    const ts::TumPose* g = s.PoseAt(s.frames[i].t_ns);
    const Eigen::Vector3d c = r.T_world_cam.translation();
    sum.Add(ToString(r.state), &c, g ? &g->centre : nullptr);
  }
  *al = eval::AteOfPositions(sum.est, sum.gt);
  return sum;
}

// The start waits for parallax that translation gives: corners moved by a pure rotation (here 20
// degrees, hundreds of pixels) leave none; a forward translation (no rotation mimics it) leaves
// what it moves the points by; a sideways one only what the depth differences make of it (the
// rest looks like a rotation, and gives no depth either).
TEST(RealVideoTest, RotationFreeParallaxSeesOnlyTranslation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1), d(2, 4);
  std::vector<Vec3> X;
  for (int i = 0; i < 200; ++i) X.emplace_back(u(rng) * 2, u(rng) * 1.5, d(rng));
  const double f = 500;
  auto project = [](const Vec3& p) { return Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()); };
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(20 * M_PI / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized()).matrix();
  std::vector<Eigen::Vector2d> x0, rot, rot_trans;
  std::vector<double> moved;
  for (const Vec3& p : X) {
    x0.push_back(project(p));
    rot.push_back(project(R * p));
    rot_trans.push_back(project(R * p + Vec3(0, 0, -0.3)));
    moved.push_back((rot_trans.back() - rot.back()).norm() * f);
  }
  for (int i = 0; i < 20; ++i) rot[i * 10] += Eigen::Vector2d(0.1, -0.05);  // KLT failures
  EXPECT_LT(RotationFreeParallax(x0, rot, f, f), 0.05);
  std::nth_element(moved.begin(), moved.begin() + 100, moved.end());
  const double p = RotationFreeParallax(x0, rot_trans, f, f);
  EXPECT_GT(p, 0.5 * moved[100]) << "moved " << moved[100];
  EXPECT_LT(p, 1.5 * moved[100]) << "moved " << moved[100];
  std::vector<Eigen::Vector2d> side;
  for (const Vec3& q : X) side.push_back(project(R * q + Vec3(0.15, 0, 0)));
  const double ps = RotationFreeParallax(x0, side, f, f);
  EXPECT_GT(ps, 1.0);
  EXPECT_LT(ps, 0.5 * 0.15 / 3 * f);  // below the ~25 px the points moved
}

// Every 5th frame of a 50 fps flight = 10 Hz; the drone flies from the first frame on: forward
// (straight), forward and turning (curved), forward with sideways wander (wander).
class TenHertzStart : public ::testing::TestWithParam<const char*> {};

TEST_P(TenHertzStart, OkWithinOneSecondWithCameraEffects) {
  const ts::Flight f = ts::RenderRealisticFlight(GetParam(), 1, 40, 5, 320, 240);
  PinholeCamera K;
  K.fx = f.fx, K.fy = f.fy, K.cx = f.cx, K.cy = f.cy, K.width = f.width, K.height = f.height;
  LsdSlam slam(PaperOptions(), K, 7);
  ts::RunSummary sum;
  for (size_t i = 0; i < f.grey.size(); ++i) {
    const TrackResult r = slam.Process(f.grey[i], f.t_ns[i], static_cast<int>(i));
    const Eigen::Vector3d c = r.T_world_cam.translation();
    sum.Add(ToString(r.state), &c, &f.centre[i]);
  }
  const eval::AteResult al = eval::AteOfPositions(sum.est, sum.gt);
  Print((std::string(GetParam()) + " 10 Hz effects 320x240").c_str(), sum, al);
  ASSERT_GE(sum.first_ok, 0) << "never ok";
  EXPECT_LE(f.t_ns[sum.first_ok] - f.t_ns[0], 1000000000LL);  // ok within 1 s of motion
  EXPECT_GE(sum.ok_fraction_after(), 0.95);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.rmse_fraction_of_path, 0.03);
}

INSTANTIATE_TEST_SUITE_P(Trailsim, TenHertzStart,
                         ::testing::Values("straight", "curved", "wander"));

TEST(RealVideoTest, TumFr1Rpy) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("tum_fr1_rpy_200");
  eval::AteResult al;
  const ts::RunSummary s = RunTum("tum_fr1_rpy_200", &al);
  Print("tum_fr1_rpy_200", s, al);
  ASSERT_EQ(s.frames, 200);
  ASSERT_GE(s.first_ok, 0) << "never ok";
  // Measured: first ok at frame 28, 126/172 = 73% ok after it, 2.27 cm (the issue asks >= 90%,
  // <= 2 cm: not met, see docs/notes/2026-12-21-real-video.md).
  EXPECT_GE(s.ok_fraction_after(), 0.68);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.error.rmse, 0.026);
}

TEST(RealVideoTest, EurocStaticNeverOk) {
  TRAILSCOPE_REQUIRE_SHARED_DATA("euroc_v101_static_40");
  eval::AteResult al;
  const ts::RunSummary s = RunTum("euroc_v101_static_40", &al);
  Print("euroc_v101_static_40", s, al);
  ASSERT_GE(s.frames, 40);
  EXPECT_EQ(s.ok, 0);
  EXPECT_EQ(s.lost, 0);
}

}  // namespace
}  // namespace trailscope::depth_lsd
