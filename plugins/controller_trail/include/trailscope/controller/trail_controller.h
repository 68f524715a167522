// The trail-following controller (issue 21): from the trail estimate of one frame (centroid and
// direction in the image), the ground plane when there is one and the validator's verdict, the
// drone's commands for the next frame period. Framework-free: plain structs in, plain struct out.
//
// The law is pure pursuit on the trail's centroid plus alignment with its direction:
//   bearing  = horizontal angle from the camera's heading to the ground point the centroid shows
//              (through the ground plane's tilt, or the configured pitch without one);
//   yaw rate = -(yaw_gain * bearing + direction_gain * direction), clamped to max_yaw_rate;
//   lateral  = -lateral_gain * (sideways distance of that ground point), clamped to max_lateral;
//   forward  = cruise speed; x compromised_factor when the validator says compromised; the
//              no-trail speed when the estimate is invalid; never below min_speed (> 0), so a
//              flight cannot stall.
// Signs: yaw rate positive = turning left (counter-clockwise seen from above), lateral positive =
// to the left, as a forward-left-up body frame has them.
#pragma once

#include <Eigen/Core>
#include <string>

#include "trailscope/types/pinhole_camera.h"

namespace trailscope::controller {

struct ControllerOptions {
  double cruise_speed_mps = 2.0;    // forward speed on a trail the validator accepts
  double compromised_factor = 0.5;  // forward speed x this when the validator says compromised
  double no_trail_speed_mps = 0.6;  // forward speed while no valid estimate is seen
  double min_speed_mps = 0.3;       // floor of the forward speed (> 0: never stops)
  double yaw_gain = 1.2;            // rad/s per rad of bearing to the centroid's ground point
  double direction_gain = 0.6;      // rad/s per rad of the trail's image direction
  double max_yaw_rate_rps = 0.9;    // |yaw rate| limit (~52 deg/s)
  double lateral_gain = 0.6;        // m/s per m of sideways distance to the centroid's point
  double max_lateral_mps = 0.8;     // |lateral velocity| limit
  double height_m = 2.5;            // the drone's height above the ground (its altimeter)
  double default_pitch_rad =
      0.419;  // camera pitch below the horizon without a ground plane (24 deg)
  // A valid ground plane is used only when its up is within this angle of the up of
  // default_pitch_rad (the camera mount, which the drone's attitude control holds up to its
  // wobble); a plane farther off is a failed estimate, not the ground, and the pitch is used.
  double max_plane_deviation_rad = 0.26;  // 15 deg
  bool IsValid(std::string* error) const;
};

// What the controller reads of one frame.
struct TrailObservation {
  bool connected = true;     // false: fly straight ahead at cruise speed (the no-detector baseline)
  bool valid = false;        // the detector has a hypothesis above its threshold
  double u = 0, v = 0;       // centroid, image pixels
  double direction_rad = 0;  // from image-up towards +u (TrailEstimate::direction_rad)
};
struct GroundObservation {
  bool valid = false;
  Eigen::Vector3d n = Eigen::Vector3d(0, -1, 0);  // plane normal in camera coordinates, up
};
enum class Verdict { kNone, kOk, kCompromised, kNo3d };

struct Command {
  double yaw_rate_rps = 0;  // positive: turn left
  double lateral_mps = 0;   // positive: to the left
  double forward_mps = 0;   // > 0
  double bearing_rad = 0;   // what it steered on (diagnostics)
  double lateral_m = 0;
  bool plane_used = false;  // the ground plane gave the level frame (else default_pitch_rad)
  std::string mode;         // "trail", "compromised", "no_trail", "straight"
};

class TrailController {
 public:
  explicit TrailController(ControllerOptions options) : o_(options) {}
  Command Step(const TrailObservation& trail, const GroundObservation& ground,
               const PinholeCamera& camera, Verdict verdict) const;
  const ControllerOptions& options() const { return o_; }

 private:
  ControllerOptions o_;
};

}  // namespace trailscope::controller
