#include "trailscope/trailsim/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace sim = trailscope::trailsim;

namespace {

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

}  // namespace

TEST(Renderer, SameSeedGivesBitIdenticalFramesFromIndependentWorlds) {
  const auto p = sim::scenario_by_name("fork");
  const sim::World w1 = sim::make_world(p, 42, 30), w2 = sim::make_world(p, 42, 30);
  const auto cam = sim::camera_for_size(160, 120);
  const sim::Renderer r1(w1, cam), r2(w2, cam);
  for (int k : {0, 17}) {
    const auto a = r1.render(k), b = r2.render(k);
    EXPECT_TRUE(same(a.bgr, b.bgr));
    EXPECT_TRUE(same(a.depth_m, b.depth_m));
    EXPECT_TRUE(same(a.trail_mask, b.trail_mask));
    EXPECT_TRUE(same(a.obstacle_mask, b.obstacle_mask));
    EXPECT_TRUE(a.T_world_cam.matrix() == b.T_world_cam.matrix());
  }
  const sim::World w3 = sim::make_world(p, 43, 30);
  EXPECT_FALSE(same(r1.render(0).bgr, sim::Renderer(w3, cam).render(0).bgr));
}

TEST(Renderer, OutputsHaveTheCameraSizeAndTypes) {
  const sim::World w = sim::make_world(sim::scenario_by_name("straight"), 1, 10);
  const auto cam = sim::camera_for_size(200, 150);
  const auto f = sim::Renderer(w, cam).render(3);
  EXPECT_EQ(f.bgr.type(), CV_8UC3);
  EXPECT_EQ(f.depth_m.type(), CV_32F);
  EXPECT_EQ(f.trail_mask.type(), CV_8U);
  EXPECT_EQ(f.obstacle_mask.type(), CV_8U);
  EXPECT_EQ(f.bgr.size(), cv::Size(200, 150));
  EXPECT_DOUBLE_EQ(f.t_s, 3 / 50.0);
  double lo, hi;
  cv::minMaxLoc(f.depth_m, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, w.params.lighting.max_range_m);
}

TEST(Renderer, TrailIsInTheLowerImageAndSkyAtTheTop) {
  const sim::World w = sim::make_world(sim::scenario_by_name("straight"), 4, 10);
  const auto cam = sim::camera_for_size(160, 120);
  const auto f = sim::Renderer(w, cam).render(0);
  const cv::Rect lower(0, cam.height / 2, cam.width, cam.height / 2);
  EXPECT_GT(cv::countNonZero(f.trail_mask(lower)), cam.width * cam.height / 40);
  EXPECT_LT(cv::countNonZero(f.trail_mask),
            cam.width * cam.height / 2);  // not trivially everywhere
  // Depth grows towards the horizon along the image centre column on the trail.
  EXPECT_GT(f.depth_m.at<float>(cam.height * 3 / 5, cam.width / 2),
            f.depth_m.at<float>(cam.height - 1, cam.width / 2));
}

TEST(Renderer, TexturedEverywhereForDirectAndFeatureSlam) {
  const sim::World w = sim::make_world(sim::scenario_by_name("curved"), 6, 10);
  const auto cam = sim::camera_for_size(320, 240);
  const auto f = sim::Renderer(w, cam).render(0);
  cv::Mat grey, gx, gy, mag;
  cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Sobel(grey, gx, CV_32F, 1, 0);
  cv::Sobel(grey, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, mag);
  // Most surface pixels (lower half: ground, trail, bushes) carry gradient.
  const cv::Mat lower = mag(cv::Rect(0, 120, 320, 120));
  EXPECT_GT(cv::countNonZero(lower > 20) / static_cast<double>(lower.total()), 0.3);
}

TEST(Flight, WandersWithinTheIssueBoundsAndMovesAtTheRightSpeed) {
  const sim::World w = sim::make_world(sim::scenario_by_name("curved"), 8, 1500);
  const auto& f = w.params.flight;
  double max_off = 0, max_heading = 0, path = 0;
  Eigen::Vector3d prev = sim::camera_pose_at(w, 0).translation();
  for (int i = 1; i < 1500; ++i) {
    const double t = i / f.fps;
    const auto T = sim::camera_pose_at(w, t);
    path += (T.translation() - prev).head<2>().norm();
    prev = T.translation();
    Eigen::Vector2d c;
    double h;
    w.trail.at(f.start_arc_m + f.speed_mps * t, &c, &h);
    const Eigen::Vector2d d = T.translation().head<2>() - c;
    max_off = std::max(max_off, std::abs(d.dot(Eigen::Vector2d(-std::sin(h), std::cos(h)))));
    const Eigen::Vector3d z = T.linear().col(2);
    double dh = std::atan2(z.y(), z.x()) - h;
    dh = std::atan2(std::sin(dh), std::cos(dh));
    max_heading = std::max(max_heading, std::abs(dh));
  }
  EXPECT_LE(max_off, f.lateral_offset_max_m + 1e-6);
  EXPECT_GT(max_off, 0.3 * f.lateral_offset_max_m);
  EXPECT_LE(max_heading * 180 / M_PI, f.heading_offset_max_deg + 2.0);
  EXPECT_GT(max_heading * 180 / M_PI, 5.0);
  EXPECT_NEAR(path / (1500 / f.fps), f.speed_mps, 0.25);
}

TEST(Flight, WanderStaysWithinIssue14sBoundsReachesThemAndLooksBackAtTheTrail) {
  const sim::World w = sim::make_world(sim::scenario_by_name("wander"), 2, 1500);
  const auto& f = w.params.flight;
  double max_off = 0, max_heading = 0, off_heading = 0;
  int far_off = 0;
  for (int i = 0; i < 1500; ++i) {
    const double t = i / f.fps;
    const auto T = sim::camera_pose_at(w, t);
    Eigen::Vector2d c;
    double h;
    w.trail.at(f.start_arc_m + f.speed_mps * t, &c, &h);
    const double off =
        (T.translation().head<2>() - c).dot(Eigen::Vector2d(-std::sin(h), std::cos(h)));
    const Eigen::Vector3d z = T.linear().col(2);
    double dh = std::atan2(z.y(), z.x()) - h;
    dh = std::atan2(std::sin(dh), std::cos(dh));
    max_off = std::max(max_off, std::abs(off));
    max_heading = std::max(max_heading, std::abs(dh));
    far_off += std::abs(off) > 0.5 * f.lateral_offset_max_m ? 1 : 0;
    off_heading += off * dh;
  }
  EXPECT_LE(max_off, f.lateral_offset_max_m + 1e-6);
  EXPECT_GT(max_off, 0.8 * f.lateral_offset_max_m);
  // Yaw wobble (1.5 deg) comes on top of the heading offset.
  EXPECT_LE(max_heading * 180 / M_PI, f.heading_offset_max_deg + 2.0);
  EXPECT_GT(max_heading * 180 / M_PI, 0.8 * f.heading_offset_max_deg);
  // The push keeps the drone more than half the maximum offset off the centre line a good part
  // of the time, and left of the trail it tends to look right (towards it), and vice versa.
  EXPECT_GT(far_off, 1500 / 3);
  EXPECT_LT(off_heading, 0.0);
}
