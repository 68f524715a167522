// Optional two-view initialisation: KLT-track corners from the first frame until the median
// parallax is large enough, then estimate the relative pose with OpenCV's essential matrix
// (RANSAC) and recoverPose. The caller turns the pose into semi-dense depth by epipolar stereo.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/depth_lsd/intrinsics.h"
#include "trailscope/depth_lsd/lie.h"
#include "trailscope/depth_lsd/options.h"

namespace trailscope::depth_lsd {

struct TwoViewResult {
  bool success = false;
  bool gave_up = false;  // waited max_wait_frames or lost the corners: start again from a new frame
  std::string reason;
  SE3 T_frame_first;                   // |t| = 1, the best-supported candidate
  int inliers = 0;                     // correspondences supporting the best-supported motion
  std::vector<int> candidate_support;  // [0] essential matrix, then homography decompositions
  std::vector<SE3> candidates;         // the motions scored (|t| = 1)
  int essential_inliers = 0, homography_inliers = 0;  // RANSAC inliers of the two models
  double median_parallax_px = 0;
  double translation_parallax_px = 0;  // median KLT displacement with the rotation taken out
};

// Correspondences (normalised image coordinates) consistent with the motion T_1_0 (|t| = 1):
// Sampson distance below `threshold` (normalised units) and positive depth in both views.
// Median image displacement (pixels) of the correspondences (normalised coordinates) that the best
// pure rotation between the views does not explain: the parallax depth can come from. The rotation
// is fitted to the bearings (Kabsch), then twice more without the pairs beyond 3x the median
// residual (KLT failures); the median is over the pairs of the last fit.
double RotationFreeParallax(const std::vector<Eigen::Vector2d>& x0,
                            const std::vector<Eigen::Vector2d>& x1, double fx, double fy);

int TwoViewSupport(const SE3& T_1_0, const std::vector<Eigen::Vector2d>& x0,
                   const std::vector<Eigen::Vector2d>& x1, double threshold);

class TwoViewInitializer {
 public:
  TwoViewInitializer(const TwoViewOptions& options, const PinholeCamera& K, uint64_t seed)
      : o_(options), K_(K), seed_(seed) {}

  void SetFirstFrame(const cv::Mat& grey8);
  TwoViewResult AddFrame(const cv::Mat& grey8);
  const cv::Mat& first_frame() const { return first_; }

 private:
  TwoViewOptions o_;
  PinholeCamera K_;
  uint64_t seed_;
  cv::Mat first_, prev_;
  std::vector<cv::Point2f> first_pts_, prev_pts_;
  int waited_ = 0;
  size_t first_count_ = 0;  // corners found on the first frame
};

}  // namespace trailscope::depth_lsd
