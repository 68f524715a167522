// A simple drone for closed-loop flights (issue 21): a point at a fixed height above the terrain
// with a heading, driven by velocity commands (forward, lateral, yaw rate) through a first-order
// response and speed / yaw-rate limits. The camera pose adds the attitude wobble of the scripted
// flights (trailsim's WobbledCameraPose); a scenario's scripted heading and lateral offsets do
// not apply. Framework-free.
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "trailscope/trailsim/world.h"

namespace trailscope::live {

struct DroneOptions {
  double speed_mps = 2.0;         // forward speed before the first command arrives
  double max_speed_mps = 4.0;     // |forward| limit
  double max_lateral_mps = 1.5;   // |lateral| limit
  double max_yaw_rate_rps = 1.2;  // |yaw rate| limit
  double response_s = 0.3;        // time constant of the first-order response to a command
  double height_m = 2.5;          // height of the camera above the terrain below it
  bool IsValid(std::string* error) const;
};

struct VelocityCommand {
  double forward_mps = 0, lateral_mps = 0, yaw_rate_rps = 0;  // body frame: left, CCW positive
};

struct DroneState {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw_rad = 0;  // heading of the body x axis, from world +x towards +y
  double forward_mps = 0, lateral_mps = 0, yaw_rate_rps = 0;  // the response so far
  double t_s = 0;
};

class DroneModel {
 public:
  DroneModel(const trailsim::World& world, DroneOptions options);
  // Puts the drone on the main trail's centre line at arc length s, heading along it, at the
  // initial speed.
  void Start(double arc_m);
  // Advances dt seconds towards `command` (limits, then the first-order response; exact
  // exponential step of the velocities, positions by the midpoint of the step).
  void Step(const VelocityCommand& command, double dt_s);
  const DroneState& state() const { return s_; }
  // The camera pose now, and at a nearby time (extrapolated with the current velocities; for the
  // motion blur of the image effects).
  Eigen::Isometry3d CameraPose() const { return CameraPoseAt(s_.t_s); }
  Eigen::Isometry3d CameraPoseAt(double t_s) const;

 private:
  const trailsim::World& w_;
  DroneOptions o_;
  DroneState s_;
};

}  // namespace trailscope::live
