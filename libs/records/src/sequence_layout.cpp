#include "trailscope/records/sequence_layout.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace trailscope::records {

std::string SequenceFrameName(int64_t index) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06lld.png", static_cast<long long>(index));
  return buf;
}

std::string SequenceFramePath(const std::string& dir, const char* folder, int64_t index) {
  return (std::filesystem::path(dir) / folder / SequenceFrameName(index)).string();
}

std::string SequenceTimeLine(double t_s) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", t_s);
  return buf;
}

std::string SequenceGroundTruthLine(double t_s, const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;  // one canonical sign
  const Eigen::Vector3d p = T.translation();
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f", t_s, p.x(), p.y(),
                p.z(), q.x(), q.y(), q.z(), q.w());
  return buf;
}

std::string SequenceGroundLine(double t_s, const GroundPlane& plane, double pitch_rad,
                               double roll_rad) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f", t_s, plane.n.x(),
                plane.n.y(), plane.n.z(), plane.d, pitch_rad, roll_rad);
  return buf;
}

std::vector<std::vector<double>> ReadSequenceRows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::vector<double>> rows;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> row;
    double v;
    while (ss >> v) row.push_back(v);
    if (!ss.eof()) throw std::runtime_error(path + ":" + std::to_string(no) + ": not a number");
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

}  // namespace trailscope::records
