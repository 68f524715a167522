// The keyframe's semi-dense inverse-depth map: one hypothesis (inverse depth, variance, validity
// counter) per level-0 pixel, updated by epipolar stereo against later frames and fused with an
// inverse-depth EKF (ICCV13 §2), then regularised, propagated to the next keyframe, hole-filled and
// rescaled (ECCV14 §3.2/3.4).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "trailscope/depth_lsd/image_pyramid.h"
#include "trailscope/depth_lsd/intrinsics.h"
#include "trailscope/depth_lsd/lie.h"
#include "trailscope/depth_lsd/options.h"

namespace trailscope::depth_lsd {

struct DepthHypothesis {
  float idepth = 0.f;  // filter state (keyframe units; mean idepth ≈ 1)
  float var = 0.f;
  float idepth_smoothed = 0.f;  // after regularisation: what tracking uses
  float var_smoothed = 0.f;
  int16_t validity = 0;
  bool valid = false;
};

// What one stereo update did, pixel by pixel (counts over the keyframe's candidate pixels).
struct StereoStats {
  int candidates = 0;             // pixels with gradient ≥ min_use_grad
  int created = 0;                // new hypotheses
  int fused = 0;                  // consistent observation fused into an existing hypothesis
  int inconsistent = 0;           // observation disagreed: variance inflated
  int dropped = 0;                // hypotheses removed (variance or validity)
  int failed_match = 0;           // SSD too large or not unique
  int skipped_geometry = 0;       // epipolar line too short / badly oriented / outside the image
  bool skipped_baseline = false;  // whole update skipped: the baseline was too small
};

struct PropagationStats {
  int carried = 0, occluded = 0, fused = 0, rejected_photometric = 0, outside = 0;
  int flat = 0;         // landed on a pixel below propagation_min_grad: dropped
  int unconfirmed = 0;  // validity below propagation_min_validity (never-confirmed fills): dropped
};

class DepthMap {
 public:
  DepthMap() = default;
  DepthMap(const PinholeCamera& K, const LsdOptions& options);

  // Selects the keyframe's candidate pixels (level-0 gradient ≥ min_use_grad, maximum over the
  // candidate window, inside the border) and keeps the window-maximum gradient image.
  void SetKeyframeImage(const ImagePyramid& keyframe);

  // Random inverse depth for every candidate pixel (ECCV14 §3.4).
  void InitializeRandom(std::mt19937_64* rng);

  // Epipolar stereo of every candidate pixel against `frame` (pose T_frame_kf maps keyframe points
  // into the frame, keyframe units) and EKF fusion. `max_epl_length` < 0 uses the options' crop.
  StereoStats Update(const ImagePyramid& keyframe, const ImagePyramid& frame, const SE3& T_frame_kf,
                     double max_epl_length = -1.0);

  // 5x5 inverse-variance weighted smoothing into idepth_smoothed/var_smoothed; drops isolated
  // hypotheses (ECCV14 §3.2 "regularisation"). Returns the number of valid hypotheses.
  int Regularize();

  // Fills empty high-gradient pixels surrounded by enough hypotheses. Returns the number filled.
  int FillHoles(const ImagePyramid& keyframe);

  // A new keyframe's map from the old one (T_new_old maps old keyframe points into the new one):
  // variances scale by (d_new/d_old)⁴, occlusions keep the nearer hypothesis (ECCV14 §3.2).
  // `old_image` is the old keyframe's level-0 CV_32F intensity (photometric consistency check).
  static DepthMap Propagate(const DepthMap& old_map, const cv::Mat& old_image,
                            const ImagePyramid& new_kf, const SE3& T_new_old,
                            PropagationStats* stats);

  // A map from idepth/variance images (NaN = none), e.g. of a keyframe whose hypotheses were
  // released; validity starts at validity_initial.
  static DepthMap FromImages(const PinholeCamera& K, const LsdOptions& options,
                             const cv::Mat& idepth, const cv::Mat& var);

  // Mean of valid inverse depths (raw); 0 when none.
  double MeanIdepth(int* count = nullptr) const;
  // idepth ← idepth·f, σ² ← σ²·f² (used to normalise the mean inverse depth to 1).
  void ScaleIdepth(double f);

  int CountValid() const;
  // CV_32F images, NaN where no valid hypothesis (smoothed values when `smoothed`).
  cv::Mat IdepthImage(bool smoothed = true) const;
  cv::Mat VarianceImage(bool smoothed = true) const;

  const std::vector<DepthHypothesis>& hypotheses() const { return h_; }
  std::vector<DepthHypothesis>& mutable_hypotheses() { return h_; }
  const std::vector<int>& candidates() const { return candidates_; }
  int width() const { return K_.width; }
  int height() const { return K_.height; }

 private:
  // Epipolar stereo of a batch of candidates (see depth_map.cpp): inputs x..prior, outputs of the
  // geometry stage epx..ok (ok = 1 when the search runs).
  enum class StereoOutcome { kOk, kFailedMatch, kGeometry };
  static constexpr int kStereoBatch = 128;
  struct StereoBatch {
    float x[kStereoBatch], y[kStereoBatch], xn[kStereoBatch], yn[kStereoBatch];
    float gx[kStereoBatch], gy[kStereoBatch], g2[kStereoBatch];
    float lo[kStereoBatch], hi[kStereoBatch], prior[kStereoBatch];
    float epx[kStereoBatch], epy[kStereoBatch], g_along2[kStereoBatch];
    float Ax[kStereoBatch], Ay[kStereoBatch], Az[kStereoBatch];
    float u_far[kStereoBatch], v_far[kStereoBatch], incx[kStereoBatch], incy[kStereoBatch],
        len[kStereoBatch];
    float reverse[kStereoBatch], ok[kStereoBatch];
  };
  void StereoGeometry(StereoBatch* g, int n, float max_len) const;
  StereoOutcome StereoSearch(const ImagePyramid& keyframe, const ImagePyramid& frame,
                             const StereoBatch& g, int c, float* out_idepth, float* out_var) const;

  PinholeCamera K_;
  LsdOptions o_;
  std::vector<DepthHypothesis> h_;
  std::vector<int> candidates_;
  // Squared level-0 gradient magnitude, maximum over the candidate window (stereo.candidate_grad_
  // radius; LSD-SLAM's "max gradient"): the candidate, propagation and hole-filling tests use it.
  std::vector<float> max_grad2_;
  // Per-update constants of the current frame pose (set in Update(); initialised so that moving a
  // map that was never updated copies defined values).
  Eigen::Matrix3f R_ = Eigen::Matrix3f::Identity();
  Eigen::Vector3f t_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f C_ = Eigen::Vector3f::Zero();  // frame camera centre in keyframe coordinates
  std::vector<float> xn_x_,
      xn_y_;  // normalised coordinates (x − cx)/fx, (y − cy)/fy per column/row
};

}  // namespace trailscope::depth_lsd
