// The drone's flight along the trail and the per-frame ground truth derived from it.
#pragma once

#include <Eigen/Geometry>

#include "trailscope/trailsim/world.h"
#include "trailscope/types/ground_plane.h"

namespace trailscope::trailsim {

// Camera pose T_world_cam (OpenCV camera axes: x right, y down, z forward) at time t seconds.
// Smooth: wandering (lateral offset, heading offset, altitude) and attitude wobble are sums of
// sinusoids whose frequencies and phases come from the world's seed.
Eigen::Isometry3d camera_pose_at(const World& world, double t_s);

// The camera pose of a drone at `position` (world, metres) heading `yaw_rad` (body x from world +x
// towards +y) at time t_s, with the scripted flights' attitude: mean pitch, pitch and roll wobble
// and yaw wobble of the world's signals at t_s. camera_pose_at is this at the scripted position
// and heading; closed-loop flights give their own.
Eigen::Isometry3d WobbledCameraPose(const World& world, const Eigen::Vector3d& position,
                                    double yaw_rad, double t_s);

// The true local ground plane in camera coordinates (trailscope/types/ground_plane.h: n·X + d = 0,
// n unit pointing up, d the camera height above it, in metres) with the camera's attitude to it,
// as ground.txt records them.
struct GroundTruthPlane : GroundPlane {
  double pitch_rad = 0;  // asin(-n_z), positive nose down
  double roll_rad = 0;   // atan2(n_x, -n_y)
};

// Least-squares plane through the terrain 2-10 m ahead of the camera (horizontal distance along its
// heading, +-4 m sideways), expressed in the camera frame of T_world_cam.
GroundTruthPlane ground_plane_at(const World& world, const Eigen::Isometry3d& T_world_cam);

}  // namespace trailscope::trailsim
