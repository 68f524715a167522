// depth_sfm on real camera recordings and on a rendered flight with real cameras' defects (issue
// 22): a 10 Hz start with blur, auto-exposure, noise and JPEG; TUM RGB-D fr1_rpy (real, 30 Hz,
// distorted, mostly rotation); EuRoC V1_01 on the ground (no motion: must never be ok). The real
// sequences come from ../shared/data and are skipped without it. Bounds: the measured numbers in
// docs/notes/2026-12-21-real-video.md with a margin.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "real_video_runs.h"
#include "shared_data.h"
#include "trailscope/depth_sfm/sparse_sfm.h"
#include "trailscope/eval/absolute_trajectory_error.h"
#include "tum_sequence.h"

namespace trailscope::depth_sfm {
namespace {

namespace ts = trailscope::testing;

void Print(const char* name, const ts::RunSummary& s, const eval::AteResult& a) {
  std::printf(
      "[%s] frames %d: ok %d lost %d initializing %d; first ok at %d; ok after it %d/%d = %.1f%%; "
      "ATE %.4f m over %zu poses, path %.4f m = %.2f%%\n",
      name, s.frames, s.ok, s.lost, s.initializing, s.first_ok, s.ok_after, s.after,
      100 * s.ok_fraction_after(), a.valid ? a.error.rmse : 0.0, s.est.size(),
      a.valid ? a.gt_path_length : 0.0, a.valid ? 100 * a.error.rmse / a.gt_path_length : 0.0);
}

ts::RunSummary RunTum(const std::string& name, eval::AteResult* al) {
  const ts::TumSequence s = ts::ReadTumSequence(ts::shared_data(name));
  const trailscope::Rectifier rect(s.camera, s.camera.width, s.camera.height);
  const CameraModel& cam = rect.output_camera();
  PinholeCamera K;
  K.fx = cam.fx, K.fy = cam.fy, K.cx = cam.cx, K.cy = cam.cy;
  K.width = s.camera.width, K.height = s.camera.height;
  SparseSfm sf(SfmOptions(), K, 5);
  ts::RunSummary sum;
  for (size_t i = 0; i < s.frames.size(); ++i) {
    const cv::Mat raw = cv::imread(s.frames[i].path, cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(raw.empty()) << s.frames[i].path;
    cv::Mat img;
    rect.apply(raw, &img);
    const FrameResult r = sf.Process(img, s.frames[i].t_ns, static_cast<int>(i));
    const ts::TumPose* g = s.PoseAt(s.frames[i].t_ns);
    const Eigen::Vector3d c = r.T_world_cam.t;
    sum.Add(ToString(r.state), &c, g ? &g->centre : nullptr);
  }
  *al = eval::AteOfPositions(sum.est, sum.gt);
  return sum;
}

// Every 5th frame of a 50 fps flight = 10 Hz; the drone flies from the first frame on: forward
// (straight), forward and turning (curved), forward with sideways wander (wander).
class TenHertzStart : public ::testing::TestWithParam<const char*> {};

TEST_P(TenHertzStart, OkWithinOneSecondWithCameraEffects) {
  const ts::Flight f = ts::RenderRealisticFlight(GetParam(), 1, 40, 5, 320, 240);
  PinholeCamera K;
  K.fx = f.fx, K.fy = f.fy, K.cx = f.cx, K.cy = f.cy, K.width = f.width, K.height = f.height;
  SparseSfm sf(SfmOptions(), K, 5);
  ts::RunSummary sum;
  for (size_t i = 0; i < f.grey.size(); ++i) {
    const FrameResult r = sf.Process(f.grey[i], f.t_ns[i], static_cast<int>(i));
    const Eigen::Vector3d c = r.T_world_cam.t;
    sum.Add(ToString(r.state), &c, &f.centre[i]);
  }
  const eval::AteResult al = eval::AteOfPositions(sum.est, sum.gt);
  Print((std::string(GetParam()) + " 10 Hz effects 320x240").c_str(), sum, al);
  ASSERT_GE(sum.first_ok, 0) << "never ok";
  EXPECT_LE(f.t_ns[sum.first_ok] - f.t_ns[0], 1000000000LL);  // ok within 1 s of motion
  EXPECT_GE(sum.ok_fraction_after(), 0.95);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.error.rmse / al.gt_path_length, 0.03);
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
  EXPECT_GE(s.ok_fraction_after(), 0.75);
  ASSERT_TRUE(al.valid);
  EXPECT_LT(al.error.rmse, 0.035);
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
}  // namespace trailscope::depth_sfm
