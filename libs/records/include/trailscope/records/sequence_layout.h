// The trailsim sequence layout (tools/trailsim/README.md): the folder a rendered or photo sequence
// is written to, and how each of its text files spells a line. trailsim writes it, source_video
// (format `trailsim`) and trailsim's SequenceReader read it, and `trailscope eval` finds the ground
// truth in it.
//
//   camera.yaml       ROS camera_info YAML (trailsim/pinhole_camera.h)
//   scenario.yaml     what made the sequence: scenario, seed, frames, size, parameters
//   times.txt         one time a frame, seconds with six decimals
//   groundtruth.txt   a TUM trajectory (tum_trajectory.h reads it): T_world_cam, the time with six
//                     decimals, the other seven numbers with nine, the quaternion's w >= 0
//   ground.txt        `t a b c d pitch_rad roll_rad`: the ground plane a x + b y + c z + d = 0 in
//                     camera coordinates, unit normal up
//   rgb/ depth/ trail_mask/ obstacle_mask/   one PNG a frame, 000000.png, 000001.png, ...
//                     (depth: 16-bit millimetres, 0 = no surface; masks: 255 inside)
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "trailscope/types/ground_plane.h"

namespace trailscope::records {

inline constexpr char kSequenceCameraFile[] = "camera.yaml";
inline constexpr char kSequenceScenarioFile[] = "scenario.yaml";
inline constexpr char kSequenceTimesFile[] = "times.txt";
inline constexpr char kSequenceGroundTruthFile[] = "groundtruth.txt";
inline constexpr char kSequenceGroundFile[] = "ground.txt";
inline constexpr char kSequenceRgbFolder[] = "rgb";
inline constexpr char kSequenceDepthFolder[] = "depth";
inline constexpr char kSequenceTrailMaskFolder[] = "trail_mask";
inline constexpr char kSequenceObstacleMaskFolder[] = "obstacle_mask";

// The first lines of groundtruth.txt and ground.txt (readers skip '#' lines).
inline constexpr char kSequenceGroundTruthHeader[] =
    "# T_world_cam (camera to world, OpenCV camera axes): t tx ty tz qx qy qz qw";
inline constexpr char kSequenceGroundHeader[] =
    "# ground plane in camera coordinates a x + b y + c z + d = 0 (unit normal up): "
    "t a b c d pitch_rad roll_rad";

// Six-digit frame file name: 42 -> "000042.png".
std::string SequenceFrameName(int64_t index);
// <dir>/<folder>/<SequenceFrameName(index)>, e.g. (seq, kSequenceRgbFolder, 42) ->
// seq/rgb/000042.png.
std::string SequenceFramePath(const std::string& dir, const char* folder, int64_t index);

// One line of each text file, without the newline.
std::string SequenceTimeLine(double t_s);  // "0.020000"
std::string SequenceGroundTruthLine(double t_s, const Eigen::Isometry3d& T_world_cam);
std::string SequenceGroundLine(double t_s, const GroundPlane& plane, double pitch_rad,
                               double roll_rad);

// The non-empty lines not starting with '#' of times.txt or ground.txt, each as its numbers.
// Throws std::runtime_error "cannot open <path>" or "<path>:<line>: not a number".
std::vector<std::vector<double>> ReadSequenceRows(const std::string& path);

}  // namespace trailscope::records
