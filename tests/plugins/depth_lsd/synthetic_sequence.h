// Test helper: synthetic flights through tests/common/planes_scene.h's corridor with exact poses
// and depth, plus small utilities shared by the depth_lsd tests.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <vector>

#include "planes_scene.h"
#include "trailscope/depth_lsd/depth_map.h"
#include "trailscope/depth_lsd/intrinsics.h"
#include "trailscope/depth_lsd/lie.h"

namespace trailscope::depth_lsd {
namespace ts = ::trailscope::testing;
}

namespace trailscope::depth_lsd::testing {

inline ts::PinholeK MakeK(int width, int height) {
  ts::PinholeK K;
  K.width = width, K.height = height;
  K.fx = K.fy = 500.0 * width / 640.0;
  K.cx = (width - 1) * 0.5, K.cy = (height - 1) * 0.5;
  return K;
}

inline PinholeCamera ToIntrinsics(const ts::PinholeK& k) {
  PinholeCamera K;
  K.fx = k.fx, K.fy = k.fy, K.cx = k.cx, K.cy = k.cy, K.width = k.width, K.height = k.height;
  return K;
}

inline Eigen::Isometry3d Pose(const Eigen::Vector3d& c, double yaw, double pitch = 0,
                              double roll = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  T.translation() = c;
  return T;
}

// Forward flight down the corridor with a gentle lateral weave and yaw, `n` frames, `length` m.
inline std::vector<Eigen::Isometry3d> CorridorFlight(int n, double length) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    const double z = length * s;
    const double x = 0.3 * std::sin(2.0 * M_PI * s);
    const double y = 0.1 * std::sin(4.0 * M_PI * s);
    const double yaw = 0.08 * std::sin(2.0 * M_PI * s + 0.5);
    const double pitch = 0.03 * std::sin(3.0 * M_PI * s);
    poses.push_back(Pose({x, y, z}, yaw, pitch));
  }
  return poses;
}

inline SE3 ToSE3(const Eigen::Isometry3d& T) {
  return SE3(Mat3(T.linear()), Vec3(T.translation()));
}

// Relative pose mapping points of camera a into camera b.
inline SE3 Relative(const Eigen::Isometry3d& T_w_b, const Eigen::Isometry3d& T_w_a) {
  return ToSE3(T_w_b.inverse() * T_w_a);
}

// Inverse-depth image (NaN where none) from a rendered depth.
inline cv::Mat InverseDepth(const cv::Mat& depth) {
  cv::Mat id(depth.size(), CV_32F);
  for (int i = 0; i < depth.rows * depth.cols; ++i) {
    const float z = depth.ptr<float>()[i];
    id.ptr<float>()[i] = std::isnan(z) || z <= 0 ? NAN : 1.f / z;
  }
  return id;
}

// Median of |est − gt|/gt over pixels with both; `count` gets the number compared.
inline double MedianRelativeError(const cv::Mat& est_idepth, const cv::Mat& gt_idepth, double scale,
                                  int* count = nullptr) {
  std::vector<double> e;
  for (int i = 0; i < est_idepth.rows * est_idepth.cols; ++i) {
    const float a = est_idepth.ptr<float>()[i], b = gt_idepth.ptr<float>()[i];
    if (std::isnan(a) || std::isnan(b)) continue;
    e.push_back(std::abs(a * scale - b) / b);
  }
  if (count) *count = static_cast<int>(e.size());
  if (e.empty()) return 1e9;
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

// Median of gt/est (the scale that best aligns est to gt in the median sense).
inline double MedianScale(const cv::Mat& est_idepth, const cv::Mat& gt_idepth) {
  std::vector<double> r;
  for (int i = 0; i < est_idepth.rows * est_idepth.cols; ++i) {
    const float a = est_idepth.ptr<float>()[i], b = gt_idepth.ptr<float>()[i];
    if (std::isnan(a) || std::isnan(b) || a <= 0) continue;
    r.push_back(b / a);
  }
  if (r.empty()) return 1.0;
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return r[r.size() / 2];
}

}  // namespace trailscope::depth_lsd::testing
