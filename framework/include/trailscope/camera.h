// Pinhole camera with radial-tangential distortion, plumb_bob (k1 k2 p1 p2 k3) or OpenCV's rational
// model (k1 k2 p1 p2 k3 k4 k5 k6), read from OpenCV FileStorage or ROS camera_info YAML, and
// undistortion / rectification to a target size (docs/conventions.md, "Files read", "Axes").
#pragma once

#include <trailscope/types/pinhole_camera.h>

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace trailscope {

struct CameraModel {
  // The focal range is the vocabulary camera's (PinholeCamera::IsValid checks the same bounds).
  static constexpr double kMinFocalPerSize = PinholeCamera::kMinFocalPerSide,
                          kMaxFocalPerSize = PinholeCamera::kMaxFocalPerSide, kMaxDistortion = 1000;
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  // k1 k2 p1 p2 k3 k4 k5 k6 (OpenCV order); k4-k6 non-zero only in the rational model.
  std::array<double, 8> dist{0, 0, 0, 0, 0, 0, 0, 0};
  std::string source;  // file it came from, for messages

  bool has_distortion() const;
  bool rational() const;  // k4, k5 or k6 non-zero: the 8-coefficient model
  cv::Matx33d K() const;
  // The undistorted part: the vocabulary's camera (trailscope/types/pinhole_camera.h) the cores
  // take.
  PinholeCamera pinhole() const { return {fx, fy, cx, cy, width, height}; }
  // Empty when the values make sense; otherwise a message naming what is wrong, with the values:
  // sizes, focal lengths within [kMinFocalPerSize, kMaxFocalPerSize] x the larger image side (a
  // field of view between ~0.6 and ~160 degrees), fx/fy within [1/4, 4], the principal point near
  // the image, distortion coefficients finite and at most kMaxDistortion in size.
  std::string check() const;
  // The same camera for images resized to (w, h): intrinsics scaled, distortion unchanged.
  CameraModel scaled(int w, int h) const;
};

// Loads a camera file; understands OpenCV FileStorage (camera_matrix / distortion_coefficients as
// !!opencv-matrix, image_width / image_height) and ROS camera_info (camera_matrix: {rows, cols,
// data}, distortion_model, distortion_coefficients, image_width, image_height). Returns false and a
// message naming the file and key.
bool load_camera(const std::string& path, CameraModel* camera, std::string* error);

// Writes a camera as ROS camera_info YAML.
bool save_camera_ros(const std::string& path, const CameraModel& camera, std::string* error);

// Undistorts (and resizes) images of `in` to an ideal pinhole camera of size (w, h) with the same
// field of view (new intrinsics from cv::getOptimalNewCameraMatrix with alpha 0: no black borders).
class Rectifier {
 public:
  Rectifier(const CameraModel& in, int out_width, int out_height);
  const CameraModel& output_camera() const { return out_; }
  void apply(const cv::Mat& src, cv::Mat* dst) const;

 private:
  CameraModel in_, out_;
  cv::Mat map1_, map2_;
  bool identity_ = false;
};

}  // namespace trailscope
