#include "trailscope/trailsim/sequence_reader.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "trailscope/records/sequence_layout.h"
#include "trailscope/records/tum_trajectory.h"

namespace trailscope::trailsim {

namespace fs = std::filesystem;

SequenceReader::SequenceReader(const std::string& dir) : dir_(dir) {
  using namespace records;
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw std::runtime_error("not a sequence folder: " + dir);
  camera_ = read_camera_yaml((root / kSequenceCameraFile).string(), &distortion_);
  const std::string times = (root / kSequenceTimesFile).string();
  for (const auto& r : ReadSequenceRows(times)) times_.push_back(r[0]);
  if (times_.empty()) throw std::runtime_error(times + " lists no frames");
  // groundtruth.txt is a TUM trajectory: the reader eval scores against (a records::ReadError,
  // a std::runtime_error, names the file and line of a bad one).
  const fs::path gt = root / kSequenceGroundTruthFile;
  if (fs::exists(gt)) {
    for (const StampedPose& p : ReadTumTrajectory(gt.string())) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = p.position;
      T.linear() = p.orientation.toRotationMatrix();
      poses_.push_back(T);
    }
    if (poses_.size() != times_.size())
      throw std::runtime_error("groundtruth.txt has " + std::to_string(poses_.size()) +
                               " poses for " + std::to_string(times_.size()) + " frames");
  }
  if (fs::exists(root / kSequenceGroundFile)) {
    for (const auto& r : ReadSequenceRows((root / kSequenceGroundFile).string())) {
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
  const std::string first_rgb = SequenceFramePath(dir, kSequenceRgbFolder, 0);
  if (!fs::exists(first_rgb)) throw std::runtime_error("missing " + first_rgb);
  has_depth_ = fs::exists(SequenceFramePath(dir, kSequenceDepthFolder, 0));
  has_trail_mask_ = fs::exists(SequenceFramePath(dir, kSequenceTrailMaskFolder, 0));
  has_obstacle_mask_ = fs::exists(SequenceFramePath(dir, kSequenceObstacleMaskFolder, 0));
  if (fs::exists(root / kSequenceScenarioFile)) {
    try {
      const YAML::Node s = YAML::LoadFile((root / kSequenceScenarioFile).string());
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
  return records::SequenceFramePath(dir_, sub, i);
}

double SequenceReader::time_s(int i) const {
  check(i);
  return times_[static_cast<size_t>(i)];
}

int64_t SequenceReader::t_ns(int i) const { return std::llround(time_s(i) * 1e9); }

cv::Mat SequenceReader::load_bgr(int i) const {
  const std::string p = path(records::kSequenceRgbFolder, i);
  cv::Mat m = cv::imread(p, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error("cannot read " + p);
  return m;
}

cv::Mat SequenceReader::load_depth_m(int i) const {
  const std::string p = path(records::kSequenceDepthFolder, i);
  cv::Mat mm = cv::imread(p, cv::IMREAD_UNCHANGED);
  if (mm.empty() || mm.type() != CV_16U) throw std::runtime_error("cannot read 16-bit depth " + p);
  cv::Mat m;
  mm.convertTo(m, CV_32F, 1e-3);
  return m;
}

cv::Mat SequenceReader::load_trail_mask(int i) const {
  const std::string p = path(records::kSequenceTrailMaskFolder, i);
  cv::Mat m = cv::imread(p, cv::IMREAD_GRAYSCALE);
  if (m.empty()) throw std::runtime_error("cannot read " + p);
  return m;
}

cv::Mat SequenceReader::load_obstacle_mask(int i) const {
  const std::string p = path(records::kSequenceObstacleMaskFolder, i);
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
