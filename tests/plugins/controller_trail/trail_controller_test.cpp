// The trail controller's law (issue 21 item 3): steering towards the centroid's ground point and
// along the trail's direction, limits, the speed rules (never zero), the straight baseline.
#include "trailscope/controller/trail_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace ctl = trailscope::controller;

namespace {

constexpr double kPi = 3.14159265358979323846;
const trailscope::PinholeCamera kCam{250, 250, 160, 120, 320, 240};  // trailsim's 320x240 camera

ctl::TrailObservation At(double u, double v, double dir = 0) {
  ctl::TrailObservation t;
  t.valid = true, t.u = u, t.v = v, t.direction_rad = dir;
  return t;
}

// The pixel where a ground point at horizontal bearing b (right positive) and range r appears, for
// a camera h above flat ground pitched down by beta.
Eigen::Vector2d Pixel(double b, double r, double h, double beta) {
  const Eigen::Vector3d level(r * std::sin(b), h, r * std::cos(b));  // x right, y down, z ahead
  const Eigen::Matrix3d R = Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d c = R * level;  // camera axes (pitched nose down by beta)
  return {kCam.fx * c.x() / c.z() + kCam.cx, kCam.fy * c.y() / c.z() + kCam.cy};
}

}  // namespace

TEST(TrailController, SteersTowardsTheTrailAndAlongIt) {
  const ctl::TrailController c{ctl::ControllerOptions{}};
  const ctl::GroundObservation none;
  const auto centre = c.Step(At(160, 200), none, kCam, ctl::Verdict::kOk);
  EXPECT_NEAR(centre.yaw_rate_rps, 0, 1e-9);
  EXPECT_NEAR(centre.lateral_mps, 0, 1e-9);
  const auto right = c.Step(At(220, 200), none, kCam, ctl::Verdict::kOk);
  EXPECT_LT(right.yaw_rate_rps, 0);  // turn right (clockwise)
  EXPECT_LT(right.lateral_mps, 0);   // move right
  EXPECT_GT(right.bearing_rad, 0);
  const auto left = c.Step(At(100, 200), none, kCam, ctl::Verdict::kOk);
  EXPECT_NEAR(left.yaw_rate_rps, -right.yaw_rate_rps, 1e-9);
  // A trail running up to the right in the image bends right: turn right.
  EXPECT_LT(c.Step(At(160, 200, 0.4), none, kCam, ctl::Verdict::kOk).yaw_rate_rps, 0);
}

TEST(TrailController, BearingIsTheGroundPointsThroughThePlaneOrThePitch) {
  ctl::ControllerOptions o;
  o.default_pitch_rad = 24 * kPi / 180;
  const ctl::TrailController c(o);
  for (double b : {-0.5, -0.2, 0.1, 0.35})
    for (double r : {3.0, 6.0, 12.0}) {
      const Eigen::Vector2d px = Pixel(b, r, 2.5, o.default_pitch_rad);
      const auto cmd = c.Step(At(px.x(), px.y()), {}, kCam, ctl::Verdict::kOk);
      EXPECT_NEAR(cmd.bearing_rad, b, 1e-6) << "b " << b << " r " << r;
      EXPECT_NEAR(cmd.lateral_m, r * std::sin(b), 1e-6);
      // The same from a ground plane of that pitch.
      ctl::GroundObservation g;
      g.valid = true;
      g.n = Eigen::Vector3d(0, -std::cos(o.default_pitch_rad), -std::sin(o.default_pitch_rad));
      ctl::ControllerOptions other = o;
      other.default_pitch_rad = o.default_pitch_rad + 0.1;  // must not be used: the plane is
      const auto with_plane =
          ctl::TrailController(other).Step(At(px.x(), px.y()), g, kCam, ctl::Verdict::kOk);
      EXPECT_TRUE(with_plane.plane_used);
      EXPECT_NEAR(with_plane.bearing_rad, b, 1e-6);
    }
  // Without the pitch a point low in the image would look much farther to the side.
  ctl::ControllerOptions level = o;
  level.default_pitch_rad = 0;
  const Eigen::Vector2d px = Pixel(0.35, 3.0, 2.5, o.default_pitch_rad);
  EXPECT_GT(std::abs(ctl::TrailController(level)
                         .Step(At(px.x(), px.y()), {}, kCam, ctl::Verdict::kOk)
                         .bearing_rad -
                     0.35),
            0.03);
}

TEST(TrailController, LimitsAndSpeedsNeverZero) {
  ctl::ControllerOptions o;
  o.no_trail_speed_mps = 0;  // still crawls at min_speed
  const ctl::TrailController c(o);
  const auto far = c.Step(At(319, 239, 1.5), {}, kCam, ctl::Verdict::kOk);
  EXPECT_DOUBLE_EQ(far.yaw_rate_rps, -o.max_yaw_rate_rps);
  EXPECT_GE(far.lateral_mps, -o.max_lateral_mps);
  EXPECT_DOUBLE_EQ(far.forward_mps, o.cruise_speed_mps);
  EXPECT_EQ(far.mode, "trail");
  const auto comp = c.Step(At(160, 200), {}, kCam, ctl::Verdict::kCompromised);
  EXPECT_DOUBLE_EQ(comp.forward_mps, o.cruise_speed_mps * o.compromised_factor);
  EXPECT_EQ(comp.mode, "compromised");
  ctl::TrailObservation lost;
  const auto nt = c.Step(lost, {}, kCam, ctl::Verdict::kOk);
  EXPECT_DOUBLE_EQ(nt.forward_mps, o.min_speed_mps);
  EXPECT_GT(nt.forward_mps, 0);
  EXPECT_EQ(nt.yaw_rate_rps, 0);
  EXPECT_EQ(nt.mode, "no_trail");
  ctl::TrailObservation straight = At(300, 200, 1.0);
  straight.connected = false;
  const auto s = c.Step(straight, {}, kCam, ctl::Verdict::kCompromised);
  EXPECT_EQ(s.yaw_rate_rps, 0);
  EXPECT_DOUBLE_EQ(s.forward_mps, o.cruise_speed_mps);
  EXPECT_EQ(s.mode, "straight");
  ctl::ControllerOptions bad;
  bad.min_speed_mps = 0;
  std::string err;
  EXPECT_FALSE(bad.IsValid(&err));
  EXPECT_NE(err.find("stall"), std::string::npos);
}

// A plane far from the mount's pitch is a failed estimate (closed loop at 320x240 gave planes
// rolled by 35 deg and level while the camera looked 24 deg down): the controller steers through
// the mount's pitch instead, and a point 0.3 rad to the left keeps its bearing.
TEST(TrailController, APlaneFarFromTheMountIsNotUsed) {
  ctl::ControllerOptions o;
  o.default_pitch_rad = 24 * kPi / 180;
  const ctl::TrailController c(o);
  const Eigen::Vector2d px = Pixel(-0.3, 4.0, 2.5, o.default_pitch_rad);
  const auto without = c.Step(At(px.x(), px.y()), {}, kCam, ctl::Verdict::kOk);
  EXPECT_FALSE(without.plane_used);
  // The plane of frame 409 of paper.yaml's flight on distractors seed 1 (pitch -0.30, roll 0.62).
  ctl::GroundObservation rolled;
  rolled.valid = true;
  rolled.n = Eigen::Vector3d(0.559, -0.776, 0.295).normalized();
  const auto with_rolled = c.Step(At(px.x(), px.y()), rolled, kCam, ctl::Verdict::kOk);
  EXPECT_FALSE(with_rolled.plane_used);
  EXPECT_DOUBLE_EQ(with_rolled.bearing_rad, without.bearing_rad);
  EXPECT_NEAR(with_rolled.bearing_rad, -0.3, 1e-6);
  EXPECT_GT(with_rolled.yaw_rate_rps, 0);  // turn left, towards it
  // Through the rolled plane the same point would have looked less than half as far left.
  ctl::ControllerOptions trusting = o;
  trusting.max_plane_deviation_rad = kPi;
  const auto trusted =
      ctl::TrailController(trusting).Step(At(px.x(), px.y()), rolled, kCam, ctl::Verdict::kOk);
  EXPECT_TRUE(trusted.plane_used);
  EXPECT_GT(trusted.bearing_rad, -0.15);
  // A plane 10 deg off the mount (slope, wobble) is still used.
  ctl::GroundObservation tilted;
  tilted.valid = true;
  tilted.n = Eigen::AngleAxisd(o.default_pitch_rad + 10 * kPi / 180, Eigen::Vector3d::UnitX()) *
             Eigen::Vector3d(0, -1, 0);
  EXPECT_TRUE(c.Step(At(px.x(), px.y()), tilted, kCam, ctl::Verdict::kOk).plane_used);
  ctl::ControllerOptions bad;
  bad.max_plane_deviation_rad = -0.1;
  std::string err;
  EXPECT_FALSE(bad.IsValid(&err));
}
