// Motion compensation of the neural field: sparse LK tracks between consecutive frames, a
// homography, and a warp of F (Santana et al. 2013; algorithms.md "Motion compensation").
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace trailscope::detector_swarm {

struct MotionOptions {
  // Grey image size the tracks are computed at (algorithms.md: 160x120).
  int width = 160;
  int height = 120;
  // goodFeaturesToTrack: corners, quality level, min distance, block size (algorithms.md: 50,
  // 0.01, 5, 3).
  int max_corners = 50;
  double quality_level = 0.01;
  double min_distance = 5.0;
  int block_size = 3;
  // cornerSubPix refinement (algorithms.md: on). Half window (7x7 search) and termination are not
  // in algorithms.md: chosen small for speed (OpenCV's sample values, half window 5 and 20
  // iterations, cost a large share of the motion step;
  // docs/notes/2026-12-14-detector-swarm-options.md) and enough for corners found with a 3x3 block
  // at 160x120.
  bool subpixel = true;
  int subpixel_half_window = 3;
  int subpixel_max_iterations = 10;
  double subpixel_epsilon = 0.03;
  // Pyramidal LK: window and number of pyramid levels (algorithms.md: 10, 5 → OpenCV maxLevel 4);
  // termination is OpenCV's default.
  int lk_window = 10;
  int lk_levels = 5;
  int lk_max_iterations = 30;
  double lk_epsilon = 0.01;
  // Keep tracks with LK error below this and motion below max_motion pixels at track size
  // (algorithms.md: 550, 50). OpenCV 4's error is the mean absolute difference per window pixel
  // (0..255), so 550 accepts every converged track; kept for fidelity.
  double max_error = 550.0;
  double max_motion = 50.0;
  // Fit a homography only with at least this many tracks (algorithms.md: 20).
  int min_tracks = 20;
  // Homography fit: least squares on all tracks (default) or RANSAC with this reprojection
  // threshold in track pixels.
  bool ransac = false;
  double ransac_threshold = 3.0;

  bool IsValid(std::string* error) const;
};

struct MotionEstimate {
  bool valid = false;                        // a homography was fitted
  std::string reason;                        // why not, when !valid
  int corners = 0;                           // corners found in the previous frame
  int tracks = 0;                            // tracks kept
  cv::Matx33d H_track = cv::Matx33d::eye();  // previous → current, at track size (160x120)
};

// What one frame contributes to tracking: its LK pyramid and its (refined) corners. Computed once
// per frame; the current frame's becomes the next frame's "previous".
struct TrackFrame {
  std::vector<cv::Mat> pyramid;
  std::vector<cv::Point2f> corners;
  bool empty() const { return pyramid.empty(); }
};

class MotionCompensator {
 public:
  // Throws std::invalid_argument on bad options.
  explicit MotionCompensator(const MotionOptions& options);

  // Grey image at track size from a BGR image of any size.
  void TrackImage(const cv::Mat& bgr, cv::Mat* grey) const;

  // Pyramid and corners of one grey track-size image.
  void Prepare(const cv::Mat& grey, TrackFrame* frame) const;

  // Homography previous → current from two prepared frames.
  MotionEstimate Estimate(const TrackFrame& prev, const TrackFrame& cur);

  // Homography previous → current from two grey track-size images (prepares both).
  MotionEstimate Estimate(const cv::Mat& prev_grey, const cv::Mat& cur_grey);

  // H (track size) expressed at another map size, pixel centres preserved.
  cv::Matx33d ToMapSize(const cv::Matx33d& H_track, cv::Size map_size) const;

  // Warps a field (CV_32F) forward with H previous → current given at the field's size; pixels
  // with no source become 0.
  static void WarpField(const cv::Mat& field, const cv::Matx33d& H_map, cv::Mat* out);

  const MotionOptions& options() const { return options_; }

 private:
  MotionOptions options_;
  TrackFrame scratch_prev_, scratch_cur_;
  std::vector<cv::Point2f> cur_pts_;
  std::vector<uchar> status_;
  std::vector<float> err_;
};

}  // namespace trailscope::detector_swarm
