#include "depth_lsd/two_view_init.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>

namespace trailscope::lsd {

void TwoViewInitializer::SetFirstFrame(const cv::Mat& grey8) {
  first_ = grey8.clone();
  prev_ = first_;
  cv::goodFeaturesToTrack(first_, first_pts_, o_.max_corners, o_.corner_quality, o_.corner_min_distance);
  prev_pts_ = first_pts_;
  waited_ = 0;
}

TwoViewResult TwoViewInitializer::AddFrame(const cv::Mat& grey8) {
  TwoViewResult r;
  ++waited_;
  if (waited_ > o_.max_wait_frames) {
    r.gave_up = true;
    r.reason = "no usable parallax within max_wait_frames";
    return r;
  }
  if (prev_pts_.size() < 8) {
    r.reason = "too few tracked corners";
    r.gave_up = true;
    return r;
  }
  std::vector<cv::Point2f> next;
  std::vector<uint8_t> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev_, grey8, prev_pts_, next, status, err);
  std::vector<cv::Point2f> f0, f1;
  std::vector<double> par;
  for (size_t i = 0; i < next.size(); ++i) {
    if (!status[i]) continue;
    f0.push_back(first_pts_[i]);
    f1.push_back(next[i]);
    par.push_back(cv::norm(next[i] - first_pts_[i]));
  }
  first_pts_ = f0, prev_pts_ = f1, prev_ = grey8.clone();
  if (f0.size() < 8) {
    r.reason = "too few tracked corners";
    r.gave_up = true;
    return r;
  }
  std::nth_element(par.begin(), par.begin() + par.size() / 2, par.end());
  r.median_parallax_px = par[par.size() / 2];
  if (r.median_parallax_px < o_.min_parallax_px) {
    r.reason = "waiting for parallax";
    return r;
  }
  const cv::Mat K = (cv::Mat_<double>(3, 3) << K_.fx, 0, K_.cx, 0, K_.fy, K_.cy, 0, 0, 1);
  // OpenCV's RANSAC draws from the thread's cv::theRNG(): seed it so the result depends only on
  // our seed and the input (the stream is reseeded on every call).
  cv::theRNG().state = seed_ ^ 0x9E3779B97F4A7C15ULL;
  cv::Mat inl;
  const cv::Mat E = cv::findEssentialMat(f0, f1, K, cv::RANSAC, o_.ransac_confidence, o_.ransac_threshold_px, inl);
  if (E.empty() || E.rows != 3) {
    r.reason = "essential matrix failed";
    return r;
  }
  cv::Mat R, t;
  const int good = cv::recoverPose(E, f0, f1, K, R, t, inl);
  r.inliers = good;
  if (good < o_.min_inlier_ratio * static_cast<double>(f0.size())) {
    r.reason = "too few inliers after recoverPose";
    return r;
  }
  Eigen::Matrix3d Re;
  Eigen::Vector3d te;
  cv::cv2eigen(R, Re);
  cv::cv2eigen(t, te);
  r.T_frame_first = SE3(Re, te.normalized());
  r.success = true;
  r.reason = "initialised";
  return r;
}

}  // namespace trailscope::lsd
