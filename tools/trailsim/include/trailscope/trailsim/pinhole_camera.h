// Pinhole intrinsics of rendered sequences (no distortion) and their ROS camera_info YAML.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace trailscope::trailsim {

struct PinholeCamera {
  int width = 640;
  int height = 480;
  double fx = 500.0, fy = 500.0;  // focal lengths in pixels
  double cx = 320.0,
         cy = 240.0;  // principal point; pixel (0, 0) is the centre of the top-left pixel

  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
};

// Intrinsics for a WxH render: the 640x480 camera (fx = fy = 500, cx = 320, cy = 240, about 65 deg
// horizontal field of view) scaled with the width; square pixels, principal point at (W/2, H/2).
// Throws std::invalid_argument for sizes outside [16, 8192].
PinholeCamera camera_for_size(int width, int height);

// ROS camera_info YAML text (image_width, image_height, camera_name, camera_matrix,
// distortion_model plumb_bob, distortion_coefficients, rectification_matrix, projection_matrix).
std::string camera_info_yaml(const PinholeCamera& cam, const std::string& camera_name);
// Reads a ROS camera_info or OpenCV-style (fx/fy/cx/cy keys absent -> camera_matrix) YAML file.
// Throws std::runtime_error naming the file and the missing key when it cannot be read.
PinholeCamera read_camera_yaml(const std::string& path, cv::Mat* distortion = nullptr);

}  // namespace trailscope::trailsim
