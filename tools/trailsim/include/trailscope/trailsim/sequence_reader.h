// Reads a sequence folder in the trailsim layout (rendered or photo sequences): frames, depth,
// masks, poses, ground planes, intrinsics. Used by the framework's source node and depth_oracle.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/trailsim/flight.h"
#include "trailscope/trailsim/pinhole_camera.h"

namespace trailscope::trailsim {

class SequenceReader {
 public:
  // Reads camera.yaml, times.txt and, when present, groundtruth.txt, ground.txt, scenario.yaml.
  // Throws std::runtime_error naming the file when the folder is not a readable sequence.
  explicit SequenceReader(const std::string& dir);

  int size() const { return static_cast<int>(times_.size()); }
  const std::string& dir() const { return dir_; }
  const PinholeCamera& camera() const { return camera_; }
  const cv::Mat& distortion() const { return distortion_; }  // 1x5 plumb_bob coefficients
  double time_s(int i) const;
  int64_t t_ns(int i) const;
  std::string scenario_name() const { return scenario_name_; }  // "" without scenario.yaml
  uint64_t seed() const { return seed_; }

  bool has_depth() const { return has_depth_; }
  bool has_trail_mask() const { return has_trail_mask_; }
  bool has_obstacle_mask() const { return has_obstacle_mask_; }
  bool has_poses() const { return !poses_.empty(); }
  bool has_ground() const { return !ground_.empty(); }

  // Loaders: throw std::out_of_range for a bad index, std::runtime_error for a missing file.
  cv::Mat load_bgr(int i) const;               // CV_8UC3
  cv::Mat load_depth_m(int i) const;           // CV_32F metres, 0 = no surface
  cv::Mat load_trail_mask(int i) const;        // CV_8U, 255 inside
  cv::Mat load_obstacle_mask(int i) const;     // CV_8U, 255 inside
  const Eigen::Isometry3d& pose(int i) const;  // T_world_cam
  const GroundTruthPlane& ground(int i) const;

 private:
  std::string path(const char* sub, int i) const;
  void check(int i) const;
  std::string dir_;
  PinholeCamera camera_;
  cv::Mat distortion_;
  std::vector<double> times_;
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>> poses_;
  std::vector<GroundTruthPlane> ground_;
  bool has_depth_ = false, has_trail_mask_ = false, has_obstacle_mask_ = false;
  std::string scenario_name_;
  uint64_t seed_ = 0;
};

}  // namespace trailscope::trailsim
