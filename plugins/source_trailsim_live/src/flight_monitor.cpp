#include "trailscope/live/flight_monitor.h"

#include <algorithm>
#include <cmath>

namespace trailscope::live {

const char* EndReasonName(EndReason r) {
  switch (r) {
    case EndReason::kNone:
      return "";
    case EndReason::kLeftTrail:
      return "left_trail";
    case EndReason::kCollision:
      return "collision";
    case EndReason::kEndOfWorld:
      return "end_of_world";
    case EndReason::kTimeout:
      return "timeout";
  }
  return "";
}

bool MonitorOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(off_trail_margin_m >= 0 && off_trail_s >= 0 && collision_m >= 0))
    return fail("off_trail_margin_m, off_trail_s and collision_m must be >= 0");
  if (!(time_limit_s >= 0)) return fail("time_limit_s must be >= 0 (0: automatic)");
  return true;
}

FlightMonitor::FlightMonitor(const trailsim::World& world, MonitorOptions options,
                             double start_arc_m, double initial_speed_mps)
    : w_(world), o_(options), start_arc_(start_arc_m), end_arc_(start_arc_m + world.travel_m) {
  time_limit_s_ = o_.time_limit_s > 0
                      ? o_.time_limit_s
                      : 2.0 * world.travel_m / std::max(initial_speed_mps, 0.1) + 30.0;
  s_.arc_m = start_arc_m;
}

const FlightStatus& FlightMonitor::Update(const Eigen::Vector3d& c, double t_s) {
  const double dt = started_ ? t_s - last_t_ : 0.0;
  started_ = true;
  last_t_ = t_s;
  s_.t_s = t_s;
  const Eigen::Vector2d xy = c.head<2>();
  // Progress: the nearest centre-line point within 6 m of the last one (so a bend that brings
  // another part of the trail near does not count as flown), never backwards.
  double arc, local_dist;
  w_.trail.Nearest(xy, s_.arc_m - 6.0, s_.arc_m + 6.0, &arc, &local_dist);
  s_.arc_m = arc;
  s_.distance_m = std::max(s_.distance_m, std::min(arc, end_arc_) - start_arc_);
  // The offset from the main trail: its nearest point anywhere.
  double any_arc, hw;
  w_.trail.Nearest(xy, 0, w_.trail.length(), &any_arc, &s_.offset_m, &hw);
  s_.half_width_m = hw;
  s_.clearance_m = trailsim::DistanceToObjects(w_, c);
  ++frames_;
  offset_sum_ += s_.offset_m;
  s_.mean_offset_m = offset_sum_ / frames_;
  if (s_.offset_m > hw + o_.off_trail_margin_m)
    s_.off_trail_for_s += dt;
  else
    s_.off_trail_for_s = 0;
  if (s_.end != EndReason::kNone) return s_;
  if (s_.clearance_m < o_.collision_m)
    s_.end = EndReason::kCollision;
  else if (s_.offset_m > hw + o_.off_trail_margin_m && s_.off_trail_for_s > o_.off_trail_s)
    s_.end = EndReason::kLeftTrail;
  else if (arc >= end_arc_)
    s_.end = EndReason::kEndOfWorld;
  else if (t_s > time_limit_s_)
    s_.end = EndReason::kTimeout;
  return s_;
}

}  // namespace trailscope::live
