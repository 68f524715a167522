#include "trailscope/records/tum_trajectory.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "trailscope/records/number_format.h"
#include "trailscope/records/read_error.h"
#include "trailscope/records/time_text.h"

namespace trailscope::records {

Trajectory ParseTumTrajectory(std::istream& in, const std::string& name) {
  Trajectory trajectory;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    std::vector<double> numbers;
    std::string token, stamp;
    while (fields >> token) {
      if (numbers.empty()) stamp = token;
      double value = 0.0;
      if (!ParseDouble(token, &value) || !std::isfinite(value)) {
        throw ReadError(name, line_number, "'" + token + "' is not a finite number");
      }
      numbers.push_back(value);
    }
    if (numbers.size() != 8) {
      throw ReadError(
          name, line_number,
          "expected 8 numbers 't tx ty tz qx qy qz qw', got " + std::to_string(numbers.size()));
    }
    StampedPose pose;
    if (!ParseSeconds(stamp, &pose.t_ns))
      throw ReadError(name, line_number, "'" + stamp + "' is not a time in seconds");
    pose.position = Eigen::Vector3d(numbers[1], numbers[2], numbers[3]);
    // Eigen's constructor takes (w, x, y, z); TUM stores x y z w.
    Eigen::Quaterniond q(numbers[7], numbers[4], numbers[5], numbers[6]);
    const double norm = q.norm();
    if (!(norm > 1e-9)) throw ReadError(name, line_number, "quaternion has zero length");
    pose.orientation = Eigen::Quaterniond(q.coeffs() / norm);
    trajectory.push_back(pose);
  }
  return trajectory;
}

Trajectory ReadTumTrajectory(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ReadError(path, 0, "cannot open trajectory file");
  return ParseTumTrajectory(in, path);
}

void WriteTumPose(std::ostream& out, const StampedPose& p) {
  const Eigen::Quaterniond& q = p.orientation;
  out << FormatSeconds(p.t_ns) << ' ' << FormatShortest(p.position.x()) << ' '
      << FormatShortest(p.position.y()) << ' ' << FormatShortest(p.position.z()) << ' '
      << FormatShortest(q.x()) << ' ' << FormatShortest(q.y()) << ' ' << FormatShortest(q.z())
      << ' ' << FormatShortest(q.w()) << '\n';
}

void WriteTumTrajectory(std::ostream& out, const Trajectory& trajectory) {
  for (const StampedPose& p : trajectory) WriteTumPose(out, p);
}

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  WriteTumTrajectory(out, trajectory);
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace trailscope::records
