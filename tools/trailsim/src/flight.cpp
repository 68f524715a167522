#include "trailscope/trailsim/flight.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace trailscope::trailsim {

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// tanh(g s) / tanh(g) (FlightParams::wander_gain); g = 0 returns s itself.
double PushWander(double s, double g) { return g == 0.0 ? s : std::tanh(g * s) / std::tanh(g); }
}  // namespace

Eigen::Isometry3d camera_pose_at(const World& w, double t) {
  const FlightParams& f = w.params.flight;
  const double s = f.start_arc_m + f.speed_mps * t;
  Eigen::Vector2d c;
  double trail_heading;
  w.trail.at(s, &c, &trail_heading);
  const Eigen::Vector2d normal(-std::sin(trail_heading), std::cos(trail_heading));
  const double lateral = PushWander(w.signal(World::kLateral, t), f.wander_gain);
  double heading = PushWander(w.signal(World::kHeading, t), f.wander_gain);
  // Looking back towards the trail: a drone left of it (lateral > 0) turns right (yaw < 0).
  if (f.heading_towards_trail > 0)
    heading = (1 - f.heading_towards_trail) * heading - f.heading_towards_trail * lateral;
  const Eigen::Vector2d xy = c + f.lateral_offset_max_m * lateral * normal;
  const double z = w.height(static_cast<float>(xy.x()), static_cast<float>(xy.y())) + f.height_m +
                   f.height_variation_m * w.signal(World::kHeight, t);
  return WobbledCameraPose(w, Eigen::Vector3d(xy.x(), xy.y(), z),
                           trail_heading + f.heading_offset_max_deg * kDeg * heading, t);
}

Eigen::Isometry3d WobbledCameraPose(const World& w, const Eigen::Vector3d& position, double yaw_rad,
                                    double t) {
  const FlightParams& f = w.params.flight;
  // Yaw/pitch/roll of a forward-left-up body frame (gravity-referenced attitude, as a drone holds
  // it), then the fixed body -> OpenCV camera rotation (cam x = -body y, y = -body z, z = body x).
  const double yaw = yaw_rad + 1.5 * kDeg * w.signal(World::kYawWobble, t);
  const double pitch = (f.pitch_deg + f.pitch_wobble_deg * w.signal(World::kPitch, t)) * kDeg;
  const double roll = f.roll_wobble_deg * kDeg * w.signal(World::kRoll, t);
  const Eigen::Matrix3d R_world_body =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *  // +pitch tips body x down
       Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  Eigen::Matrix3d R_body_cam;
  R_body_cam << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_world_body * R_body_cam;
  T.translation() = position;
  return T;
}

GroundTruthPlane ground_plane_at(const World& w, const Eigen::Isometry3d& T_world_cam) {
  const Eigen::Matrix3d R = T_world_cam.linear();
  const Eigen::Vector3d o = T_world_cam.translation();
  Eigen::Vector2d fwd(R(0, 2), R(1, 2));  // optical axis projected on the horizontal
  if (fwd.norm() < 1e-6) fwd = Eigen::Vector2d(R(0, 1), R(1, 1));  // looking straight down
  fwd.normalize();
  const Eigen::Vector2d left(-fwd.y(), fwd.x());
  // z = a x + b y + c by least squares over a 9x9 grid 2-10 m ahead, +-4 m sideways.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (int i = 0; i <= 8; ++i)
    for (int j = -4; j <= 4; ++j) {
      const Eigen::Vector2d p = o.head<2>() + (2.0 + i) * fwd + 1.0 * j * left;
      const Eigen::Vector3d row(p.x() - o.x(), p.y() - o.y(), 1.0);  // centred for conditioning
      const double z = w.height(static_cast<float>(p.x()), static_cast<float>(p.y()));
      AtA += row * row.transpose();
      Atb += row * z;
    }
  const Eigen::Vector3d abc = AtA.ldlt().solve(Atb);
  // z - a (x - ox) - b (y - oy) - c = 0  ->  n_w = (-a, -b, 1) / |.|, through (ox, oy, c).
  Eigen::Vector3d n_w(-abc.x(), -abc.y(), 1.0);
  const double norm = n_w.norm();
  n_w /= norm;
  const double d_w = -n_w.dot(Eigen::Vector3d(o.x(), o.y(), abc.z()));
  GroundTruthPlane g;
  g.n = R.transpose() * n_w;
  g.d = n_w.dot(o) + d_w;
  g.pitch_rad = std::asin(std::clamp(-g.n.z(), -1.0, 1.0));  // conventions.md
  g.roll_rad = std::atan2(g.n.x(), -g.n.y());
  return g;
}

}  // namespace trailscope::trailsim
