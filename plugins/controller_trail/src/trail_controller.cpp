#include "trailscope/controller/trail_controller.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace trailscope::controller {

namespace {
bool Fail(std::string* error, const char* msg) {
  if (error) *error = msg;
  return false;
}
}  // namespace

bool ControllerOptions::IsValid(std::string* error) const {
  if (!(min_speed_mps > 0)) return Fail(error, "min_speed_mps must be > 0 (a flight cannot stall)");
  if (!(cruise_speed_mps >= min_speed_mps && no_trail_speed_mps >= 0))
    return Fail(error, "cruise_speed_mps must be >= min_speed_mps, no_trail_speed_mps >= 0");
  if (!(compromised_factor >= 0 && compromised_factor <= 1))
    return Fail(error, "compromised_factor must be in [0, 1]");
  if (!(max_yaw_rate_rps > 0 && max_lateral_mps >= 0 && yaw_gain >= 0 && direction_gain >= 0 &&
        lateral_gain >= 0))
    return Fail(error, "gains must be >= 0 and max_yaw_rate_rps > 0");
  if (!(height_m > 0)) return Fail(error, "height_m must be > 0");
  if (!(max_plane_deviation_rad >= 0)) return Fail(error, "max_plane_deviation_rad must be >= 0");
  return true;
}

Command TrailController::Step(const TrailObservation& trail, const GroundObservation& ground,
                              const PinholeCamera& cam, Verdict verdict) const {
  Command c;
  if (!trail.connected) {  // the baseline: straight ahead at cruise speed
    c.forward_mps = o_.cruise_speed_mps;
    c.mode = "straight";
    return c;
  }
  if (!trail.valid || !(cam.fx > 0) || !(cam.fy > 0)) {
    // Nothing to steer on: hold the heading and creep on, so the detector sees new ground.
    c.forward_mps = std::max(o_.min_speed_mps, o_.no_trail_speed_mps);
    c.mode = "no_trail";
    return c;
  }
  // The level frame of the camera: the plane's normal when there is one, else the configured
  // pitch (camera y down, z forward; pitched nose down by b, up is (0, -cos b, -sin b), so that
  // pitch = asin(-n_z) as conventions.md has it). A plane far from the mount's up is not used:
  // in closed loop at 320x240 the depth branch gives planes rolled by 20-35 deg or level while the
  // camera looks 24 deg down (docs/notes/2026-12-22-closed-loop-2.md), and through such a plane a
  // point 0.4 rad to the left has a bearing of 0.07 rad: the drone stops turning towards the trail.
  const Eigen::Vector3d mount_up(0, -std::cos(o_.default_pitch_rad),
                                 -std::sin(o_.default_pitch_rad));
  Eigen::Vector3d up = mount_up;
  if (ground.valid && ground.n.allFinite() && ground.n.norm() > 0.5) {
    const Eigen::Vector3d n = ground.n.normalized();
    if (std::acos(std::clamp(n.dot(mount_up), -1.0, 1.0)) <= o_.max_plane_deviation_rad) {
      up = n;
      c.plane_used = true;
    }
  }
  const Eigen::Vector3d z(0, 0, 1);
  Eigen::Vector3d fwd = z - z.dot(up) * up;
  if (fwd.norm() < 1e-6) fwd = Eigen::Vector3d(0, -1, 0) - Eigen::Vector3d(0, -1, 0).dot(up) * up;
  fwd.normalize();
  const Eigen::Vector3d right = fwd.cross(up).normalized();  // z x (-y) = +x
  const Eigen::Vector3d ray((trail.u - cam.cx) / cam.fx, (trail.v - cam.cy) / cam.fy, 1.0);
  const Eigen::Vector3d r = ray.normalized();
  c.bearing_rad = std::atan2(r.dot(right), r.dot(fwd));  // positive: the point is to the right
  // Sideways distance of the ground point: its horizontal range from the depression angle and
  // the flight height (scale-free: monocular maps have no metric d), times sin(bearing).
  const double sin_dep = -r.dot(up);
  if (sin_dep > 0.05) {
    const double range = o_.height_m * std::sqrt(std::max(0.0, 1 - sin_dep * sin_dep)) / sin_dep;
    c.lateral_m = std::min(range, 30.0) * std::sin(c.bearing_rad);
  }
  c.yaw_rate_rps =
      std::clamp(-(o_.yaw_gain * c.bearing_rad + o_.direction_gain * trail.direction_rad),
                 -o_.max_yaw_rate_rps, o_.max_yaw_rate_rps);
  c.lateral_mps =
      std::clamp(-o_.lateral_gain * c.lateral_m, -o_.max_lateral_mps, o_.max_lateral_mps);
  c.forward_mps = o_.cruise_speed_mps;
  c.mode = "trail";
  if (verdict == Verdict::kCompromised) {
    c.forward_mps *= o_.compromised_factor;
    c.mode = "compromised";
  }
  c.forward_mps = std::max(c.forward_mps, o_.min_speed_mps);
  return c;
}

}  // namespace trailscope::controller
