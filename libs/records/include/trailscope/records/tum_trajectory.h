// TUM trajectory files (docs/conventions.md): one pose a line, `t tx ty tz qx qy qz qw`, t in
// seconds, the camera-to-world pose T_world_cam. Lines that are empty or start with '#' are
// skipped. Times are integer nanoseconds in memory and exact decimal text in the file
// (time_text.h): a Unix-epoch stamp survives the round trip to the nanosecond.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace trailscope::records {

struct StampedPose {
  int64_t t_ns = 0;                                                 // sensor time
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // camera centre in the world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // R_world_cam, unit
};

using Trajectory = std::vector<StampedPose>;

// Reads a TUM file. Quaternions are normalised; a zero or non-finite one, a line without exactly
// 8 numbers, or a missing file throw ReadError naming the file and line.
Trajectory ReadTumTrajectory(const std::string& path);

// Parses TUM text; `name` is used in error messages in place of a file name.
Trajectory ParseTumTrajectory(std::istream& in, const std::string& name);

// Writes a TUM file: the time as fixed-point seconds with nine decimals, the other numbers as
// round-trip (shortest exact) decimals, so Read(Write(x)) == x.
// Throws std::runtime_error when the file cannot be written.
void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);
void WriteTumTrajectory(std::ostream& out, const Trajectory& trajectory);
// One line of it (with the newline): the run's sink writes trajectory.txt a pose at a time.
void WriteTumPose(std::ostream& out, const StampedPose& pose);

}  // namespace trailscope::records
