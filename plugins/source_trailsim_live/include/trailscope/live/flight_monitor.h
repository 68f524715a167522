// Where a closed-loop flight stands and when it ends (issue 21): progress along the main trail's
// centre line, the offset from it, and the four ends: the drone left the trail, came too near an
// object, reached the end of the world, or ran out of time. Ground truth only: the source and the
// flight scorer see it, never an estimator. Framework-free.
#pragma once

#include <Eigen/Core>
#include <string>

#include "trailscope/trailsim/world.h"

namespace trailscope::live {

enum class EndReason { kNone, kLeftTrail, kCollision, kEndOfWorld, kTimeout };
const char* EndReasonName(EndReason r);  // "", "left_trail", "collision", "end_of_world", "timeout"

struct MonitorOptions {
  // Off the trail: the terrain point below the camera centre farther than half the local trail
  // width plus this from the main trail's centre line (a fork's branch counts as off the trail)...
  double off_trail_margin_m = 0.5;
  double off_trail_s = 1.0;  // ... for longer than this
  double collision_m = 0.3;  // the camera centre this near an object's surface
  double time_limit_s = 0;   // 0: twice the time the flight takes at the initial speed, + 30 s
  bool IsValid(std::string* error) const;
};

struct FlightStatus {
  double t_s = 0;
  double arc_m = 0;         // arc length of the nearest centre-line point, from the trail's start
  double distance_m = 0;    // progress along the centre line since the start (never decreases)
  double offset_m = 0;      // distance from the main trail's centre line
  double half_width_m = 0;  // local half width there
  double clearance_m = 0;   // to the nearest object surface
  double off_trail_for_s = 0;  // how long the drone has been off the trail without a break
  double mean_offset_m = 0;    // over every frame so far
  EndReason end = EndReason::kNone;
};

class FlightMonitor {
 public:
  // `start_arc_m`: where the flight starts; it ends at start + world.travel_m.
  FlightMonitor(const trailsim::World& world, MonitorOptions options, double start_arc_m,
                double initial_speed_mps);
  // The drone's camera centre at time t_s (one call per rendered frame, in time order).
  const FlightStatus& Update(const Eigen::Vector3d& camera_centre, double t_s);
  const FlightStatus& status() const { return s_; }
  double time_limit_s() const { return time_limit_s_; }

 private:
  const trailsim::World& w_;
  MonitorOptions o_;
  double start_arc_, end_arc_, time_limit_s_;
  double last_t_ = 0, offset_sum_ = 0;
  long frames_ = 0;
  bool started_ = false;
  FlightStatus s_;
};

}  // namespace trailscope::live
