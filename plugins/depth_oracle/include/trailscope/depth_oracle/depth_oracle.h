// depth_oracle core: turns ground-truth depth and poses into what a depth source emits — keyframes
// with inverse depth and variance (NaN = no estimate) and a camera pose per frame — with optional
// degradations (noise, semi-dense or sparse selection, unknown monocular scale). The ablation's
// upper bound; it lets ground and detector stages be tested before the SLAM plugins exist.
// Framework-free: the node adapter maps packets onto OracleInput / OracleResult.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "trailscope/types/depth_density.h"

namespace trailscope::depth_oracle {

struct OracleOptions {
  // A keyframe every N processed frames (the first processed frame is a keyframe). 10 at 50 fps
  // gives 5 keyframes a second, a little more often than LSD-SLAM makes them in forward flight.
  int keyframe_every_n = 10;
  // dense: every pixel with a surface; semi_dense: only pixels whose grey-level gradient is at
  // least min_gradient (LSD-SLAM's semi-dense selection); sparse: only corners.
  DepthDensity density = DepthDensity::kDense;
  // Semi-dense threshold on the central-difference gradient magnitude of the grey image
  // (algorithms.md: minUseGrad, paper 10, LSD-SLAM default 5).
  double min_gradient = 10.0;
  // Sparse: at most this many corners (cv::goodFeaturesToTrack, Shi-Tomasi), with this quality
  // level (fraction of the best corner's score) and minimum distance in pixels.
  int max_corners = 500;
  double corner_quality = 0.01;
  double corner_min_distance_px = 8.0;
  // Gaussian noise on the metric inverse depth (1/m), per pixel, seeded. 0 = exact.
  double idepth_noise_sigma = 0.0;
  // Variance reported for the inverse depth (1/m^2) on top of idepth_noise_sigma^2.
  double base_variance = 1e-6;
  // Monocular mimic: depths are multiplied and pose translations multiplied by this scale, so the
  // map's metric scale is unknown to the consumer. 1 = metric. 0 = draw the scale from the seed,
  // log-uniformly in [random_scale_min, random_scale_max].
  double scale = 1.0;
  double random_scale_min = 0.25;
  double random_scale_max = 4.0;
  // Express poses relative to the first processed frame (as monocular SLAM's world starts at its
  // first camera). false = the ground truth's world frame.
  bool origin_at_first_frame = false;
  // Depths outside [min_depth_m, max_depth_m] are "no estimate".
  double min_depth_m = 0.1;
  double max_depth_m = 60.0;

  bool IsValid(std::string* error) const;
};

struct OracleInput {
  int64_t seq = 0;
  int64_t t_ns = 0;
  cv::Mat bgr;      // CV_8UC3 (or CV_8U grey); used for semi-dense / sparse selection
  cv::Mat depth_m;  // CV_32F metric depth along the optical axis, 0 (or NaN) = none
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();  // ground truth
};

struct OracleKeyframe {
  int id = 0;
  int64_t seq = 0, t_ns = 0;
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();  // scaled translation
  double scale = 1.0;  // translation and depth scale applied (the monocular factor)
  cv::Mat idepth;      // CV_32F inverse depth in the scaled map's units, NaN = no estimate
  cv::Mat variance;    // CV_32F variance of idepth, NaN where idepth is NaN
  DepthDensity density = DepthDensity::kDense;
  int points = 0;       // pixels with an estimate
  double coverage = 0;  // points / pixels
};

struct OracleResult {
  bool ok = false;
  std::string reason;  // why ok is false, or a note ("keyframe", "tracking")
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();  // this frame's (scaled) pose
  double scale = 1.0;
  bool is_keyframe = false;
  OracleKeyframe keyframe;  // valid when is_keyframe
};

class DepthOracle {
 public:
  // Throws std::invalid_argument when options are invalid (IsValid's message).
  DepthOracle(const OracleOptions& options, uint64_t seed);

  // One frame. Input errors (empty or mismatched images) are reported in the result, not thrown.
  OracleResult process(const OracleInput& in);

  double scale() const { return scale_; }
  const OracleOptions& options() const { return opt_; }

 private:
  Eigen::Isometry3d map_pose(const Eigen::Isometry3d& T_world_cam);
  OracleOptions opt_;
  std::mt19937_64 rng_;
  double scale_ = 1.0;
  int frames_ = 0;
  int next_keyframe_id_ = 0;
  bool have_origin_ = false;
  Eigen::Isometry3d T_origin_inv_ = Eigen::Isometry3d::Identity();
};

}  // namespace trailscope::depth_oracle
