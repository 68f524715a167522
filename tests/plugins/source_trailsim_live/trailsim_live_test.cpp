// The closed-loop source's core (issue 21 item 4): the drone model's response and limits, and
// each way a flight ends (the flight monitor), on 20 m worlds.
#include <gtest/gtest.h>

#include <cmath>

#include "trailscope/live/drone_model.h"
#include "trailscope/live/flight_monitor.h"
#include "trailscope/trailsim/flight.h"

namespace live = trailscope::live;
namespace sim = trailscope::trailsim;

namespace {

sim::World World20(const char* scenario, uint64_t seed = 1) {
  return sim::MakeWorldForLength(sim::scenario_by_name(scenario), seed, 20.0);
}

}  // namespace

TEST(DroneModel, FirstOrderResponseLimitsAndTheWobbledCamera) {
  const sim::World w = World20("straight");
  live::DroneOptions o;
  o.speed_mps = 2.0, o.response_s = 0.3, o.max_yaw_rate_rps = 1.0;
  live::DroneModel d(w, o);
  d.Start(6.0);
  EXPECT_NEAR(d.state().xy.x(), 6.0, 1e-9);  // straight trail along +x
  live::VelocityCommand c;
  c.forward_mps = 2.0;
  for (int i = 0; i < 25; ++i) d.Step(c, 0.04);
  EXPECT_NEAR(d.state().xy.x(), 8.0, 1e-6);
  EXPECT_NEAR(d.state().t_s, 1.0, 1e-12);
  // A yaw-rate step: after one time constant 63% of the (limited) command.
  c.yaw_rate_rps = 5.0;  // above the limit
  for (int i = 0; i < 30; ++i) d.Step(c, 0.01);
  EXPECT_NEAR(d.state().yaw_rate_rps, 1.0 * (1 - std::exp(-1.0)), 1e-9);
  for (int i = 0; i < 300; ++i) d.Step(c, 0.01);
  EXPECT_NEAR(d.state().yaw_rate_rps, 1.0, 1e-3);
  // The camera: 2.5 m above the terrain, pitched down as the scripted flights are.
  const Eigen::Isometry3d T = d.CameraPose();
  const Eigen::Vector3d p = T.translation();
  EXPECT_NEAR(p.z() - w.height(static_cast<float>(p.x()), static_cast<float>(p.y())), 2.5, 1e-4);
  EXPECT_LT(T.linear().col(2).z(), -0.3);  // looking down ~24 deg
}

TEST(FlightMonitor, OnTheCentreLineItReachesTheEnd) {
  const sim::World w = World20("curved", 2);
  live::FlightMonitor m(w, {}, 6.0, 2.0);
  live::FlightStatus s;
  for (int k = 0; k < 2000 && s.end == live::EndReason::kNone; ++k) {
    Eigen::Vector2d c;
    double h;
    w.trail.at(6.0 + 0.08 * k, &c, &h);
    s = m.Update({c.x(), c.y(), 2.5}, k * 0.04);
  }
  EXPECT_EQ(s.end, live::EndReason::kEndOfWorld);
  EXPECT_NEAR(s.distance_m, 20.0, 0.1);
  EXPECT_NEAR(s.t_s, 10.0, 0.1);
  EXPECT_LT(s.mean_offset_m, 0.01);
  EXPECT_STREQ(live::EndReasonName(s.end), "end_of_world");
}

TEST(FlightMonitor, LeavingTheTrailForMoreThanASecondEndsIt) {
  const sim::World w = World20("straight", 3);
  live::FlightMonitor m(w, {}, 6.0, 2.0);
  // 3 m to the side (half width ~0.75 + 0.5 margin): off from the first frame, ended after > 1 s.
  live::FlightStatus s;
  int k = 0;
  for (; k < 100 && s.end == live::EndReason::kNone; ++k) {
    Eigen::Vector2d c;
    double h;
    w.trail.at(6.0 + 0.08 * k, &c, &h);
    s = m.Update({c.x(), c.y() + 3.0, 2.5}, k * 0.04);
  }
  EXPECT_EQ(s.end, live::EndReason::kLeftTrail);
  EXPECT_GE(k, 26);  // the first frame more than 1 s off: 1.0 s (rounding) or 1.04 s
  EXPECT_LE(k, 27);
  EXPECT_NEAR(s.offset_m, 3.0, 0.01);
  // Back on the trail in time resets the clock.
  live::FlightMonitor m2(w, {}, 6.0, 2.0);
  for (int j = 0; j < 100; ++j) {
    const double side = (j / 20) % 2 ? 0.0 : 3.0;  // 0.8 s off, 0.8 s on
    s = m2.Update({6.0 + 0.08 * j, w.trail.points[0].y() + side, 2.5}, j * 0.04);
  }
  EXPECT_NE(s.end, live::EndReason::kLeftTrail);
}

TEST(FlightMonitor, AForksBranchIsOffTheTrail) {
  const sim::World w = World20("fork", 1);
  ASSERT_EQ(w.branches.size(), 1u);
  live::FlightMonitor m(w, {}, 6.0, 2.0);
  live::FlightStatus s;
  const sim::TrailPath& b = w.branches[0];
  for (int k = 0; k < 200 && s.end == live::EndReason::kNone; ++k) {
    Eigen::Vector2d c;
    double h;
    b.at(std::min(0.08 * k, b.length()), &c, &h);  // along the branch's centre line
    s = m.Update({c.x(), c.y(), 2.5}, k * 0.04);
  }
  EXPECT_EQ(s.end, live::EndReason::kLeftTrail);
  EXPECT_LT(s.distance_m, 15.0);
}

TEST(FlightMonitor, NearAnObjectIsACollisionAndTimeIsLimited) {
  const sim::World w = World20("straight", 4);
  const sim::SceneObject* trunk = nullptr;
  for (const auto& o : w.objects)
    if (o.shape == sim::SceneObject::Shape::kCylinder && o.axis.z() > 0.99f && o.length > 5)
      trunk = &o;
  ASSERT_NE(trunk, nullptr);
  live::FlightMonitor m(w, {}, 6.0, 2.0);
  const Eigen::Vector3d near =
      (trunk->p + 2.5f * trunk->axis).cast<double>() + Eigen::Vector3d(trunk->radius + 0.2, 0, 0);
  EXPECT_EQ(m.Update(near, 0).end, live::EndReason::kCollision);
  live::MonitorOptions o;
  o.time_limit_s = 1.0;
  live::FlightMonitor slow(w, o, 6.0, 2.0);
  live::FlightStatus s;
  for (int k = 0; k < 100 && s.end == live::EndReason::kNone; ++k)
    s = slow.Update({6.0 + 0.001 * k, w.trail.points[0].y(), 2.5}, k * 0.04);
  EXPECT_EQ(s.end, live::EndReason::kTimeout);
  EXPECT_NEAR(s.t_s, 1.04, 1e-9);
  // The automatic limit: twice the time at the initial speed plus 30 s.
  EXPECT_DOUBLE_EQ(live::FlightMonitor(w, {}, 6.0, 2.0).time_limit_s(), 2 * 20.0 / 2.0 + 30);
}
