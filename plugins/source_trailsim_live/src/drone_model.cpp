#include "trailscope/live/drone_model.h"

#include <algorithm>
#include <cmath>

#include "trailscope/trailsim/flight.h"

namespace trailscope::live {

bool DroneOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(speed_mps >= 0 && max_speed_mps > 0 && speed_mps <= max_speed_mps))
    return fail("speed_mps must be in [0, max_speed_mps] and max_speed_mps > 0");
  if (!(max_lateral_mps >= 0 && max_yaw_rate_rps > 0))
    return fail("max_lateral_mps must be >= 0 and max_yaw_rate_rps > 0");
  if (!(response_s >= 0)) return fail("response_s must be >= 0");
  if (!(height_m >= 0.5)) return fail("height_m must be >= 0.5");
  return true;
}

DroneModel::DroneModel(const trailsim::World& world, DroneOptions options)
    : w_(world), o_(options) {}

void DroneModel::Start(double arc_m) {
  double heading;
  w_.trail.at(arc_m, &s_.xy, &heading);
  s_.yaw_rad = heading;
  s_.forward_mps = o_.speed_mps;
  s_.lateral_mps = s_.yaw_rate_rps = 0;
  s_.t_s = 0;
}

void DroneModel::Step(const VelocityCommand& c, double dt) {
  const double fwd = std::clamp(c.forward_mps, -o_.max_speed_mps, o_.max_speed_mps);
  const double lat = std::clamp(c.lateral_mps, -o_.max_lateral_mps, o_.max_lateral_mps);
  const double yr = std::clamp(c.yaw_rate_rps, -o_.max_yaw_rate_rps, o_.max_yaw_rate_rps);
  // v(t + dt) = target + (v - target) exp(-dt / tau): the exact step of a first-order lag.
  const double a = o_.response_s > 0 ? std::exp(-dt / o_.response_s) : 0.0;
  const double f0 = s_.forward_mps, l0 = s_.lateral_mps, y0 = s_.yaw_rate_rps;
  s_.forward_mps = fwd + (f0 - fwd) * a;
  s_.lateral_mps = lat + (l0 - lat) * a;
  s_.yaw_rate_rps = yr + (y0 - yr) * a;
  // Midpoint rule over the step: mean velocities and the heading half-way.
  const double yaw_mid = s_.yaw_rad + 0.25 * dt * (y0 + s_.yaw_rate_rps);
  const double vf = 0.5 * (f0 + s_.forward_mps), vl = 0.5 * (l0 + s_.lateral_mps);
  const Eigen::Vector2d fwd_dir(std::cos(yaw_mid), std::sin(yaw_mid));
  const Eigen::Vector2d left_dir(-fwd_dir.y(), fwd_dir.x());
  s_.xy += dt * (vf * fwd_dir + vl * left_dir);
  s_.yaw_rad += 0.5 * dt * (y0 + s_.yaw_rate_rps);
  s_.t_s += dt;
}

Eigen::Isometry3d DroneModel::CameraPoseAt(double t_s) const {
  const double dt = t_s - s_.t_s;
  const double yaw = s_.yaw_rad + dt * s_.yaw_rate_rps;
  const Eigen::Vector2d fwd_dir(std::cos(s_.yaw_rad), std::sin(s_.yaw_rad));
  const Eigen::Vector2d left_dir(-fwd_dir.y(), fwd_dir.x());
  const Eigen::Vector2d xy = s_.xy + dt * (s_.forward_mps * fwd_dir + s_.lateral_mps * left_dir);
  const double z = w_.height(static_cast<float>(xy.x()), static_cast<float>(xy.y())) + o_.height_m;
  return trailsim::WobbledCameraPose(w_, Eigen::Vector3d(xy.x(), xy.y(), z), yaw, t_s);
}

}  // namespace trailscope::live
