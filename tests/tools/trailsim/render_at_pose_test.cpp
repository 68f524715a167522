// Rendering at any pose (issue 21, item 1): a world built for a trail length, frames at a pose of
// one's own with the same ground truth, the trail's nearest point and the clearance to objects.
// The named scenarios stay bit-identical: frozen_scenarios_test checks their checksums.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "trailscope/trailsim/flight.h"
#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/renderer.h"

namespace sim = trailscope::trailsim;

namespace {

bool Same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

}  // namespace

TEST(RenderAtPose, AWorldForALengthIsTheWorldOfTheFramesThatFlyIt) {
  const auto p = sim::scenario_by_name("fork");
  const int frames = 40;
  const sim::World a = sim::make_world(p, 9, frames);
  const sim::World b = sim::MakeWorldForLength(p, 9, p.flight.speed_mps * frames / p.flight.fps);
  EXPECT_EQ(a.travel_m, b.travel_m);
  EXPECT_DOUBLE_EQ(a.travel_m, 0.8);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  const auto cam = sim::camera_for_size(160, 120);
  const sim::Renderer ra(a, cam), rb(b, cam);
  for (int k : {0, 39}) {
    const auto fa = ra.render(k), fb = rb.render(k);
    EXPECT_TRUE(Same(fa.bgr, fb.bgr));
    EXPECT_TRUE(Same(fa.depth_m, fb.depth_m));
  }
  // A longer flight needs a longer trail and more forest.
  const sim::World c = sim::MakeWorldForLength(p, 9, 100.0);
  EXPECT_GT(c.trail.length(), p.flight.start_arc_m + 100.0 + p.lighting.max_range_m);
  EXPECT_GT(c.objects.size(), a.objects.size());
  EXPECT_THROW(sim::MakeWorldForLength(p, 9, -1.0), std::invalid_argument);
}

TEST(RenderAtPose, TheScriptedPoseIsTheWobbledPoseAtTheScriptedPlace) {
  const sim::World w = sim::MakeWorldForLength(sim::scenario_by_name("curved"), 2, 20.0);
  for (double t : {0.0, 1.3, 7.7}) {
    const Eigen::Isometry3d T = sim::camera_pose_at(w, t);
    // Undo the wobble's yaw: the body x axis's heading, then rebuild.
    const Eigen::Vector3d z_cam = T.linear().col(2);
    EXPECT_LT(z_cam.z(), 0);  // nose down
    const Eigen::Isometry3d again =
        sim::WobbledCameraPose(w, T.translation(), std::atan2(z_cam.y(), z_cam.x()), t);
    // Same attitude up to the yaw wobble (1.5 deg at most) and the roll's tiny effect on the
    // heading of the optical axis.
    EXPECT_LT(Eigen::AngleAxisd(T.linear().transpose() * again.linear()).angle(), 0.06);
    EXPECT_EQ((T.translation() - again.translation()).norm(), 0.0);
  }
}

TEST(RenderAtPose, AFrameAtAnOwnPoseHasGroundTruthOfThatPose) {
  const sim::World w = sim::MakeWorldForLength(sim::scenario_by_name("straight"), 4, 20.0);
  const auto cam = sim::camera_for_size(160, 120);
  const sim::Renderer r(w, cam);
  // 0.8 m left of the centre line at arc 10 m, 2.5 m up, heading along the trail.
  Eigen::Vector2d c;
  double h;
  w.trail.at(10.0, &c, &h);
  const Eigen::Vector2d left(-std::sin(h), std::cos(h));
  const Eigen::Vector2d xy = c + 0.8 * left;
  const double z = w.height(static_cast<float>(xy.x()), static_cast<float>(xy.y())) + 2.5;
  const Eigen::Isometry3d T = sim::WobbledCameraPose(w, {xy.x(), xy.y(), z}, h, 3.0);
  const sim::RenderedFrame f = r.render_pose(T, 3.0, 7);
  EXPECT_EQ(f.index, 7);
  EXPECT_TRUE(f.T_world_cam.matrix() == T.matrix());
  EXPECT_NEAR(f.ground.d, 2.5, 0.1);  // flat terrain with 3 cm undulation
  // Every ground pixel's depth puts its point on the terrain (the ground truth is of this pose).
  int checked = 0;
  for (int v = 70; v < 120; v += 7)
    for (int u = 5; u < 160; u += 11) {
      const float d = f.depth_m.at<float>(v, u);
      if (!(d > 0) || f.obstacle_mask.at<uint8_t>(v, u)) continue;
      const Eigen::Vector3d X =
          T * Eigen::Vector3d((u - cam.cx) / cam.fx * d, (v - cam.cy) / cam.fy * d, d);
      if (X.z() - w.height(static_cast<float>(X.x()), static_cast<float>(X.y())) > 0.05) continue;
      EXPECT_NEAR(X.z(), w.height(static_cast<float>(X.x()), static_cast<float>(X.y())), 0.01);
      ++checked;
    }
  EXPECT_GT(checked, 50);
  // Turned 90 degrees away from the trail, the camera sees far less of it.
  const Eigen::Isometry3d away = sim::WobbledCameraPose(w, {xy.x(), xy.y(), z}, h + 1.57, 3.0);
  EXPECT_LT(cv::countNonZero(r.render_pose(away, 3.0).trail_mask),
            cv::countNonZero(f.trail_mask) / 3);
}

TEST(RenderAtPose, NearestPointOfTheTrailAndClearanceToObjects) {
  const sim::World w = sim::MakeWorldForLength(sim::scenario_by_name("curved"), 5, 30.0);
  Eigen::Vector2d c;
  double h, hw;
  w.trail.at(17.3, &c, &h, &hw);
  const Eigen::Vector2d p = c + 1.2 * Eigen::Vector2d(-std::sin(h), std::cos(h));
  double s, dist, hw2;
  w.trail.Nearest(p, 10.0, 25.0, &s, &dist, &hw2);
  EXPECT_NEAR(s, 17.3, 0.05);
  EXPECT_NEAR(dist, 1.2, 0.01);
  EXPECT_NEAR(hw2, hw, 0.01);
  // A window that excludes the true foot gives the nearest point inside the window.
  w.trail.Nearest(p, 0.0, 12.0, &s, &dist);
  EXPECT_NEAR(s, 12.0, 0.21);
  EXPECT_GT(dist, 1.2);

  // A trunk: the clearance beside it is the gap to its surface, inside it 0.
  const sim::SceneObject* trunk = nullptr;
  for (const auto& o : w.objects)
    if (o.shape == sim::SceneObject::Shape::kCylinder && o.axis.z() > 0.99f && o.length > 5) {
      trunk = &o;
      break;
    }
  ASSERT_NE(trunk, nullptr);
  const Eigen::Vector3d mid = (trunk->p + 3.f * trunk->axis).cast<double>();
  Eigen::Vector3d side = trunk->axis.cast<double>().cross(Eigen::Vector3d::UnitX()).normalized();
  const Eigen::Vector3d q = mid + (trunk->radius + 0.2) * side;
  EXPECT_LE(sim::DistanceToObjects(w, q), 0.2 + 1e-4);
  EXPECT_EQ(sim::DistanceToObjects(w, mid), 0.0);
  EXPECT_GT(sim::DistanceToObjects(w, Eigen::Vector3d(c.x(), c.y(), 1e4)), 100.0);
}

TEST(RenderAtPose, EffectsWithTheScriptedPosesAreTheSequenceEffects) {
  auto p = sim::scenario_by_name("dark");
  p.effects.motion_blur = 0.7;
  const sim::World w = sim::make_world(p, 6, 20);
  const sim::Renderer r(w, sim::camera_for_size(160, 120));
  const sim::RenderedFrame f = r.render(11);
  cv::Mat a = f.bgr.clone(), b = f.bgr.clone();
  sim::apply_image_effects(r, f, &a);
  sim::ApplyImageEffects(
      r, f, [&](double t) { return sim::camera_pose_at(w, t); }, &b);
  EXPECT_TRUE(Same(a, b));
  EXPECT_FALSE(Same(a, f.bgr));
}
