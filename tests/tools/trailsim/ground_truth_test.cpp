// Ground truth consistency (issue 3): photometric warp with true depth and poses, trail pixels on
// the ground plane, obstacles above it, pitch consistent with the pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "trailscope/trailsim/renderer.h"

namespace sim = trailscope::trailsim;

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

Eigen::Vector3d back_project(const trailscope::PinholeCamera& c, int u, int v, double z) {
  return {(u - c.cx) / c.fx * z, (v - c.cy) / c.fy * z, z};
}

float bilinear(const cv::Mat& g, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  auto at = [&](int yy, int xx) { return static_cast<float>(g.at<uint8_t>(yy, xx)); };
  return (1 - ay) * ((1 - ax) * at(y0, x0) + ax * at(y0, x0 + 1)) +
         ay * ((1 - ax) * at(y0 + 1, x0) + ax * at(y0 + 1, x0 + 1));
}

struct WarpStats {
  double warp_median = NAN, still_median = NAN, warp_mean = NAN, still_mean = NAN;
  size_t pixels = 0;
};

// Warps frame a into frame b with a's depth and both poses; compares on unoccluded pixels.
WarpStats warp_error(const trailscope::PinholeCamera& cam, const sim::RenderedFrame& a,
                     const sim::RenderedFrame& b) {
  cv::Mat ga, gb;
  cv::cvtColor(a.bgr, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(b.bgr, gb, cv::COLOR_BGR2GRAY);
  const Eigen::Isometry3d T_b_a = b.T_world_cam.inverse() * a.T_world_cam;
  std::vector<double> warp, still;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const float z = a.depth_m.at<float>(v, u);
      if (!(z > 0)) continue;
      const Eigen::Vector3d Xb = T_b_a * back_project(cam, u, v, z);
      if (Xb.z() < 0.1) continue;
      const double ub = cam.fx * Xb.x() / Xb.z() + cam.cx, vb = cam.fy * Xb.y() / Xb.z() + cam.cy;
      if (ub < 1 || vb < 1 || ub > cam.width - 2 || vb > cam.height - 2) continue;
      // Unoccluded: b's depth around the target agrees with the warped depth.
      bool visible = true;
      for (int dy = 0; dy <= 1 && visible; ++dy)
        for (int dx = 0; dx <= 1 && visible; ++dx) {
          const float zb =
              b.depth_m.at<float>(static_cast<int>(vb) + dy, static_cast<int>(ub) + dx);
          visible = zb > 0 && std::abs(zb - Xb.z()) < 0.02 * Xb.z();
        }
      if (!visible) continue;
      warp.push_back(std::abs(ga.at<uint8_t>(v, u) - bilinear(gb, ub, vb)));
      still.push_back(std::abs(static_cast<double>(ga.at<uint8_t>(v, u)) - gb.at<uint8_t>(v, u)));
    }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? NAN : s / v.size();
  };
  WarpStats st;
  st.warp_median = median(warp), st.still_median = median(still);
  st.warp_mean = mean(warp), st.still_mean = mean(still);
  st.pixels = warp.size();
  return st;
}

class GroundTruthTest : public ::testing::TestWithParam<const char*> {};

TEST_P(GroundTruthTest, WarpWithTrueDepthAndPosesReproducesTheNextFrame) {
  const auto p = sim::scenario_by_name(GetParam());
  const sim::World w = sim::make_world(p, 11, 60);
  const trailscope::PinholeCamera cam = sim::camera_for_size(320, 240);
  const sim::Renderer r(w, cam);
  for (int k : {0, 37}) {
    const auto a = r.render(k), b = r.render(k + 1);
    const WarpStats s = warp_error(cam, a, b);
    SCOPED_TRACE(::testing::Message() << GetParam() << " frame " << k);
    EXPECT_GT(s.pixels, static_cast<size_t>(cam.width * cam.height / 4));
    EXPECT_LT(s.warp_median, 6.0);
    // Under half of the error without motion. In the dark scenario most of both medians are 0-1
    // grey levels (8-bit quantisation of a dim image), so the ratio is taken on the means there.
    if (s.still_median >= 3) {
      EXPECT_LT(s.warp_median, 0.5 * s.still_median) << "still " << s.still_median;
    }
    EXPECT_LT(s.warp_mean, 0.5 * s.still_mean) << "still " << s.still_mean;
  }
}

TEST_P(GroundTruthTest, WarpOverSeveralFramesStillMatches) {
  const sim::World w = sim::make_world(sim::scenario_by_name(GetParam()), 3, 60);
  const trailscope::PinholeCamera cam = sim::camera_for_size(320, 240);
  const sim::Renderer r(w, cam);
  const WarpStats s = warp_error(cam, r.render(10), r.render(20));  // 0.2 s apart
  EXPECT_LT(s.warp_median, 6.0);
  EXPECT_LT(s.warp_median, 0.5 * s.still_median);
  EXPECT_LT(s.warp_mean, 0.5 * s.still_mean);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, GroundTruthTest,
                         ::testing::Values("straight", "curved", "fork", "distractors", "slope",
                                           "dark", "wander", "litter"));

class FlatScenarioTest : public ::testing::TestWithParam<const char*> {};

TEST_P(FlatScenarioTest, TrailPixelsLieOnTheGroundPlaneAndObstaclesAboveIt) {
  const sim::World w = sim::make_world(sim::scenario_by_name(GetParam()), 5, 100);
  const trailscope::PinholeCamera cam = sim::camera_for_size(320, 240);
  const sim::Renderer r(w, cam);
  size_t obstacle_pixels = 0;
  for (int k : {0, 50, 99}) {
    const auto f = r.render(k);
    std::vector<double> trail_dist, obstacle_h;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const float z = f.depth_m.at<float>(v, u);
        if (!(z > 0)) continue;
        const Eigen::Vector3d X = back_project(cam, u, v, z);
        const double h = f.ground.n.dot(X) + f.ground.d;
        if (f.trail_mask.at<uint8_t>(v, u)) trail_dist.push_back(std::abs(h));
        if (f.obstacle_mask.at<uint8_t>(v, u)) obstacle_h.push_back(h);
        // The masks are disjoint: the trail is ground, obstacles are above it.
        ASSERT_FALSE(f.trail_mask.at<uint8_t>(v, u) && f.obstacle_mask.at<uint8_t>(v, u));
      }
    SCOPED_TRACE(::testing::Message() << GetParam() << " frame " << k);
    ASSERT_GT(trail_dist.size(), 500u) << "the trail must be visible";
    EXPECT_LT(median(trail_dist), 0.05);
    obstacle_pixels += obstacle_h.size();
    if (obstacle_h.size() > 50) {
      EXPECT_GT(median(obstacle_h), w.params.obstacle_height_m);
      const double below = std::count_if(obstacle_h.begin(), obstacle_h.end(), [&](double h) {
        return h < 0.8 * w.params.obstacle_height_m;
      });
      EXPECT_LT(below / obstacle_h.size(), 0.05);
    }
  }
  EXPECT_GT(obstacle_pixels, 1000u) << "a forest has obstacles";
}

TEST_P(FlatScenarioTest, PitchFromThePoseAndThePlaneEqualsTheReportedPitch) {
  const sim::World w = sim::make_world(sim::scenario_by_name(GetParam()), 9, 200);
  const sim::Renderer r(w, sim::camera_for_size(64, 48));
  double min_pitch = 10, max_pitch = -10;
  for (int k = 0; k < 200; k += 20) {
    const auto f = r.render(k);
    const Eigen::Matrix3d R = f.T_world_cam.linear();
    // conventions.md: beta = asin(-n_z), rho = atan2(n_x, -n_y), n unit and up.
    EXPECT_NEAR(f.ground.n.norm(), 1.0, 1e-9);
    EXPECT_NEAR(f.ground.pitch_rad, std::asin(-f.ground.n.z()), 1e-12);
    EXPECT_NEAR(f.ground.roll_rad, std::atan2(f.ground.n.x(), -f.ground.n.y()), 1e-12);
    // On flat terrain the plane's normal is the world's up, so the pitch follows from the pose.
    const Eigen::Vector3d n_world = R * f.ground.n;
    EXPECT_GT(n_world.z(), std::cos(2.0 * M_PI / 180));
    const double pitch_from_pose = std::asin(-(R.transpose() * Eigen::Vector3d::UnitZ()).z());
    EXPECT_NEAR(f.ground.pitch_rad, pitch_from_pose, 1.5 * M_PI / 180);
    // d is the camera's height above the ground.
    const Eigen::Vector3d o = f.T_world_cam.translation();
    EXPECT_NEAR(f.ground.d, o.z() - w.height(static_cast<float>(o.x()), static_cast<float>(o.y())),
                0.1);
    min_pitch = std::min(min_pitch, f.ground.pitch_rad),
    max_pitch = std::max(max_pitch, f.ground.pitch_rad);
  }
  // The camera looks down (nose down: positive pitch) and wobbles.
  EXPECT_GT(min_pitch, 0.2);
  EXPECT_GT(max_pitch - min_pitch, 0.5 * M_PI / 180);
}

INSTANTIATE_TEST_SUITE_P(Flat, FlatScenarioTest,
                         ::testing::Values("straight", "curved", "fork", "distractors", "dark",
                                           "wander", "litter"));

TEST(SlopeScenario, GroundPlaneFollowsTheSlopeNotGravity) {
  const sim::World w = sim::make_world(sim::scenario_by_name("slope"), 2, 100);
  const sim::Renderer r(w, sim::camera_for_size(64, 48));
  const auto f = r.render(0);
  const Eigen::Vector3d n_world = f.T_world_cam.linear() * f.ground.n;
  const double tilt = std::acos(n_world.z()) * 180 / M_PI;
  EXPECT_NEAR(tilt, w.params.terrain.slope_deg, 4.0);
}

}  // namespace

namespace {

TEST(GroundTruthFullSize, WarpAt640x480) {
  const sim::World w = sim::make_world(sim::scenario_by_name("curved"), 1, 20);
  const trailscope::PinholeCamera cam = sim::camera_for_size(640, 480);
  const sim::Renderer r(w, cam);
  const WarpStats s = warp_error(cam, r.render(4), r.render(5));
  std::printf(
      "640x480 curved k->k+1: warp median %.2f mean %.2f, no-motion median %.2f mean %.2f, "
      "%zu pixels\n",
      s.warp_median, s.warp_mean, s.still_median, s.still_mean, s.pixels);
  EXPECT_LT(s.warp_median, 6.0);
  EXPECT_LT(s.warp_median, 0.5 * s.still_median);
}

}  // namespace
