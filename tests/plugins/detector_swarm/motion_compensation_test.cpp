#include "trailscope/detector_swarm/motion_compensation.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "test_scenes.h"

namespace trailscope::detector_swarm {
namespace {

// A textured 640x480 view and the same scene shifted by (16, 8) px: at 160x120 the homography is
// the translation (4, 2), and a field blob at 80x60 moves by (2, 1).
TEST(MotionCompensationTest, KnownShiftMovesTheFieldByTheSameShift) {
  const cv::Mat world = testing::Texture(cv::Size(720, 560), 8, cv::Scalar(100, 110, 120), 40, 3);
  const cv::Mat prev = world(cv::Rect(40, 40, 640, 480)).clone();
  const cv::Mat cur = world(cv::Rect(40 - 16, 40 - 8, 640, 480)).clone();  // content moves +16,+8
  MotionCompensator mc{MotionOptions{}};
  cv::Mat g0, g1;
  mc.TrackImage(prev, &g0);
  mc.TrackImage(cur, &g1);
  const MotionEstimate e = mc.Estimate(g0, g1);
  ASSERT_TRUE(e.valid) << e.reason;
  EXPECT_GE(e.tracks, 20);
  EXPECT_NEAR(e.H_track(0, 2), 4.0, 0.15);
  EXPECT_NEAR(e.H_track(1, 2), 2.0, 0.15);
  EXPECT_NEAR(e.H_track(0, 0), 1.0, 0.01);
  EXPECT_NEAR(e.H_track(1, 1), 1.0, 0.01);

  cv::Mat field = cv::Mat::zeros(60, 80, CV_32F), warped;
  cv::circle(field, cv::Point(40, 30), 6, cv::Scalar(1.0), -1);
  cv::GaussianBlur(field, field, cv::Size(0, 0), 2.0);
  MotionCompensator::WarpField(field, mc.ToMapSize(e.H_track, field.size()), &warped);
  const cv::Moments m0 = cv::moments(field), m1 = cv::moments(warped);
  EXPECT_NEAR(m1.m10 / m1.m00 - m0.m10 / m0.m00, 2.0, 0.1);
  EXPECT_NEAR(m1.m01 / m1.m00 - m0.m01 / m0.m00, 1.0, 0.1);

  // RANSAC option agrees.
  MotionOptions o;
  o.ransac = true;
  MotionCompensator mr(o);
  const MotionEstimate er = mr.Estimate(g0, g1);
  ASSERT_TRUE(er.valid);
  EXPECT_NEAR(er.H_track(0, 2), 4.0, 0.15);
}

TEST(MotionCompensationTest, FlatImagesLeaveTheFieldAlone) {
  const cv::Mat flat(120, 160, CV_8U, cv::Scalar(90));
  MotionCompensator mc{MotionOptions{}};
  const MotionEstimate e = mc.Estimate(flat, flat);
  EXPECT_FALSE(e.valid);
  EXPECT_FALSE(e.reason.empty());
}

TEST(MotionCompensationTest, MapScalingKeepsPixelCentres) {
  MotionCompensator mc{MotionOptions{}};
  const cv::Matx33d I = mc.ToMapSize(cv::Matx33d::eye(), cv::Size(80, 60));
  EXPECT_NEAR(cv::norm(I - cv::Matx33d::eye()), 0.0, 1e-12);
  const cv::Matx33d T(1, 0, 4, 0, 1, 2, 0, 0, 1);
  const cv::Matx33d Tm = mc.ToMapSize(T, cv::Size(80, 60));
  EXPECT_NEAR(Tm(0, 2), 2.0, 1e-12);
  EXPECT_NEAR(Tm(1, 2), 1.0, 1e-12);
}

}  // namespace
}  // namespace trailscope::detector_swarm
