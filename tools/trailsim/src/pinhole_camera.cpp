#include "trailscope/trailsim/pinhole_camera.h"

#include <yaml-cpp/yaml.h>

#include <sstream>
#include <stdexcept>

namespace trailscope::trailsim {

PinholeCamera camera_for_size(int width, int height) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("camera size must be within 16..8192 pixels, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 500.0 * width / 640.0;
  c.cx = width / 2.0;
  c.cy = height / 2.0;
  return c;
}

std::string camera_info_yaml(const PinholeCamera& c, const std::string& name) {
  YAML::Emitter out;
  auto matrix = [&](const char* key, int rows, int cols, const std::vector<double>& data) {
    out << YAML::Key << key << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "rows" << YAML::Value << rows;
    out << YAML::Key << "cols" << YAML::Value << cols;
    out << YAML::Key << "data" << YAML::Value << YAML::Flow << data;
    out << YAML::EndMap;
  };
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << c.width;
  out << YAML::Key << "image_height" << YAML::Value << c.height;
  out << YAML::Key << "camera_name" << YAML::Value << name;
  matrix("camera_matrix", 3, 3, {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1});
  out << YAML::Key << "distortion_model" << YAML::Value << "plumb_bob";
  matrix("distortion_coefficients", 1, 5, {0, 0, 0, 0, 0});
  matrix("rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  matrix("projection_matrix", 3, 4, {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0});
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

PinholeCamera read_camera_yaml(const std::string& path, cv::Mat* distortion) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot read camera file " + path + ": " + e.what());
  }
  auto need = [&](const char* key) {
    if (!root[key]) throw std::runtime_error("camera file " + path + ": missing key '" + key + "'");
    return root[key];
  };
  PinholeCamera c;
  try {
    c.width = need("image_width").as<int>();
    c.height = need("image_height").as<int>();
    const auto k = need("camera_matrix")["data"].as<std::vector<double>>();
    if (k.size() != 9) throw std::runtime_error("camera_matrix.data must have 9 numbers");
    c.fx = k[0], c.cx = k[2], c.fy = k[4], c.cy = k[5];
    if (distortion) {
      // The key is optional: without it (or with no numbers) the camera has no distortion, five
      // zeros (cv::Mat of an empty vector cannot be reshaped: it threw cv::Exception).
      std::vector<double> dist;
      if (root["distortion_coefficients"])
        dist = root["distortion_coefficients"]["data"].as<std::vector<double>>();
      if (dist.empty()) dist.assign(5, 0.0);
      *distortion = cv::Mat(dist, true).reshape(1, 1);
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error("camera file " + path + ": " + e.what());
  }
  return c;
}

}  // namespace trailscope::trailsim
