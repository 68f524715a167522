#include "trailscope/trailsim/sequence_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "trailscope/trailsim/sequence_writer.h"

namespace trailscope::trailsim {

namespace fs = std::filesystem;

namespace {

// Non-empty, non-comment lines of a text file, each parsed as numbers.
std::vector<std::vector<double>> read_rows(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open " + p.string());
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
    if (!ss.eof())
      throw std::runtime_error(p.string() + ":" + std::to_string(no) + ": not a number");
    if (!row.empty()) rows.push_back(row);
  }
  return rows;
}

}  // namespace

SequenceReader::SequenceReader(const std::string& dir) : dir_(dir) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw std::runtime_error("not a sequence folder: " + dir);
  camera_ = read_camera_yaml((root / "camera.yaml").string(), &distortion_);
  for (const auto& r : read_rows(root / "times.txt")) times_.push_back(r[0]);
  if (times_.empty()) throw std::runtime_error((root / "times.txt").string() + " lists no frames");
  if (fs::exists(root / "groundtruth.txt")) {
    for (const auto& r : read_rows(root / "groundtruth.txt")) {
      if (r.size() != 8) throw std::runtime_error("groundtruth.txt: need 8 numbers a line");
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = Eigen::Vector3d(r[1], r[2], r[3]);
      T.linear() = Eigen::Quaterniond(r[7], r[4], r[5], r[6]).normalized().toRotationMatrix();
      poses_.push_back(T);
    }
    if (poses_.size() != times_.size())
      throw std::runtime_error("groundtruth.txt has " + std::to_string(poses_.size()) +
                               " poses for " + std::to_string(times_.size()) + " frames");
  }
  if (fs::exists(root / "ground.txt")) {
    for (const auto& r : read_rows(root / "ground.txt")) {
      if (r.size() != 7) throw std::runtime_error("ground.txt: need 7 numbers a line");
      GroundTruthPlane g;
      g.n = Eigen::Vector3d(r[1], r[2], r[3]);
      g.d = r[4];
      g.pitch_rad = r[5];
      g.roll_rad = r[6];
      ground_.push_back(g);
    }
    if (ground_.size() != times_.size())
      throw std::runtime_error("ground.txt has " + std::to_string(ground_.size()) + " planes for " +
                               std::to_string(times_.size()) + " frames");
  }
  if (!fs::exists(root / "rgb" / frame_file_name(0)))
    throw std::runtime_error("missing " + (root / "rgb" / frame_file_name(0)).string());
  has_depth_ = fs::exists(root / "depth" / frame_file_name(0));
  has_trail_mask_ = fs::exists(root / "trail_mask" / frame_file_name(0));
  has_obstacle_mask_ = fs::exists(root / "obstacle_mask" / frame_file_name(0));
  if (fs::exists(root / "scenario.yaml")) {
    try {
      const YAML::Node s = YAML::LoadFile((root / "scenario.yaml").string());
      if (s["scenario"]) scenario_name_ = s["scenario"].as<std::string>();
      if (s["seed"]) seed_ = s["seed"].as<uint64_t>();
    } catch (const YAML::Exception& e) {
      throw std::runtime_error("scenario.yaml in " + dir + ": " + e.what());
    }
  }
}

void SequenceReader::check(int i) const {
  if (i < 0 || i >= size())
    throw std::out_of_range("frame " + std::to_string(i) + " outside 0.." +
                            std::to_string(size() - 1));
}

std::string SequenceReader::path(const char* sub, int i) const {
  check(i);
  return (fs::path(dir_) / sub / frame_file_name(i)).string();
}

double SequenceReader::time_s(int i) const {
  check(i);
  return times_[static_cast<size_t>(i)];
}

int64_t SequenceReader::t_ns(int i) const { return std::llround(time_s(i) * 1e9); }

cv::Mat SequenceReader::load_bgr(int i) const {
  const std::string p = path("rgb", i);
  cv::Mat m = cv::imread(p, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error("cannot read " + p);
  return m;
}

cv::Mat SequenceReader::load_depth_m(int i) const {
  const std::string p = path("depth", i);
  cv::Mat mm = cv::imread(p, cv::IMREAD_UNCHANGED);
  if (mm.empty() || mm.type() != CV_16U) throw std::runtime_error("cannot read 16-bit depth " + p);
  cv::Mat m;
  mm.convertTo(m, CV_32F, 1e-3);
  return m;
}

cv::Mat SequenceReader::load_trail_mask(int i) const {
  const std::string p = path("trail_mask", i);
  cv::Mat m = cv::imread(p, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + p);
  return m;
}

cv::Mat SequenceReader::load_obstacle_mask(int i) const {
  const std::string p = path("obstacle_mask", i);
  cv::Mat m = cv::imread(p, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + p);
  return m;
}

const Eigen::Isometry3d& SequenceReader::pose(int i) const {
  check(i);
  if (poses_.empty()) throw std::runtime_error("sequence " + dir_ + " has no groundtruth.txt");
  return poses_[static_cast<size_t>(i)];
}

const GroundTruthPlane& SequenceReader::ground(int i) const {
  check(i);
  if (ground_.empty()) throw std::runtime_error("sequence " + dir_ + " has no ground.txt");
  return ground_[static_cast<size_t>(i)];
}

}  // namespace trailscope::trailsim
