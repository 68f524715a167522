// The camera of rendered sequences (trailscope/types/pinhole_camera.h, no distortion) and its ROS
// camera_info YAML.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "trailscope/types/pinhole_camera.h"

namespace trailscope::trailsim {

// Intrinsics for a WxH render: the 640x480 camera (fx = fy = 500, cx = 320, cy = 240, about 65 deg
// horizontal field of view) scaled with the width; square pixels, principal point at (W/2, H/2).
// Throws std::invalid_argument for sizes outside [16, 8192].
PinholeCamera camera_for_size(int width, int height);

// ROS camera_info YAML text (image_width, image_height, camera_name, camera_matrix,
// distortion_model plumb_bob, distortion_coefficients, rectification_matrix, projection_matrix).
std::string camera_info_yaml(const PinholeCamera& cam, const std::string& camera_name);
// Reads a ROS camera_info or OpenCV-style (fx/fy/cx/cy keys absent -> camera_matrix) YAML file.
// distortion_coefficients is optional: when absent, *distortion is 1x5 zeros. Throws
// std::runtime_error naming the file and the missing key when it cannot be read.
PinholeCamera read_camera_yaml(const std::string& path, cv::Mat* distortion = nullptr);

}  // namespace trailscope::trailsim
