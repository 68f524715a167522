// Synthetic flights through the planes_scene corridor with exact poses and depth, for the SfM
// sequence tests and benchmarks.
#pragma once

#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "planes_scene.h"
#include "trailscope/depth_sfm/intrinsics.h"

namespace trailscope::depth_sfm::testing {

struct FlightFrame {
  Eigen::Isometry3d T_world_cam;
  cv::Mat grey;
  cv::Mat depth;
};

inline trailscope::testing::PinholeK Pinhole() { return {}; }

inline PinholeCamera IntrinsicsOf(const trailscope::testing::PinholeK& k) {
  PinholeCamera K;
  K.fx = k.fx, K.fy = k.fy, K.cx = k.cx, K.cy = k.cy, K.width = k.width, K.height = k.height;
  return K;
}

inline Eigen::Isometry3d MakePose(const Eigen::Vector3d& c, double yaw, double pitch, double roll) {
  // OpenCV camera axes: yaw about y (down), pitch about x (right), roll about z (forward).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  T.translation() = c;
  return T;
}

// A forward flight down the corridor with lateral sway, height change and yaw: `frames` poses over
// `length` metres of forward motion.
inline std::vector<Eigen::Isometry3d> CorridorFlight(int frames, double length = 3.6) {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < frames; ++i) {
    const double a = static_cast<double>(i) / std::max(1, frames - 1);
    const Eigen::Vector3d c(0.5 * std::sin(2 * M_PI * a), 0.15 * std::sin(4 * M_PI * a),
                            0.2 + length * a);
    poses.push_back(
        MakePose(c, 0.12 * std::sin(2 * M_PI * a + 0.5), 0.08, 0.03 * std::sin(6 * M_PI * a)));
  }
  return poses;
}

inline std::vector<FlightFrame> RenderFlight(const std::vector<Eigen::Isometry3d>& poses,
                                             uint32_t scene_seed = 3) {
  const auto scene = trailscope::testing::make_corridor_scene(scene_seed);
  std::vector<FlightFrame> out;
  for (const Eigen::Isometry3d& T : poses) {
    auto view = trailscope::testing::render_rects(scene, Pinhole(), T);
    out.push_back({T, view.grey, view.depth});
  }
  return out;
}

// FNV-1a over the pose matrices and the scene seed: the key of a cached rendering.
inline uint64_t FlightKey(const std::vector<Eigen::Isometry3d>& poses, uint32_t scene_seed) {
  uint64_t h = 1469598103934665603ull ^ scene_seed;
  for (const Eigen::Isometry3d& T : poses) {
    const Eigen::Matrix4d M = T.matrix();
    const auto* b = reinterpret_cast<const unsigned char*>(M.data());
    for (size_t i = 0; i < sizeof(double) * 16; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  return h;
}

// Grey images of a flight (no depth), rendered once and cached as raw bytes in the build tree
// (TRAILSCOPE_BINARY_DIR/test_cache): rendering is ~50 ms a frame, reading the cache ~0.1 ms.
// Written to a temporary file and renamed, so concurrent test processes never read half a file.
inline std::vector<cv::Mat> RenderFlightGrey(const std::vector<Eigen::Isometry3d>& poses,
                                             uint32_t scene_seed = 3) {
  const auto K = Pinhole();
  std::vector<cv::Mat> out;
#ifdef TRAILSCOPE_BINARY_DIR
  const size_t frame_bytes = static_cast<size_t>(K.width) * K.height;
  const std::filesystem::path dir = std::filesystem::path(TRAILSCOPE_BINARY_DIR) / "test_cache";
  char name[64];
  std::snprintf(name, sizeof(name), "sfm_flight_%016llx.raw",
                static_cast<unsigned long long>(FlightKey(poses, scene_seed)));
  const std::filesystem::path file = dir / name;
  if (FILE* f = std::fopen(file.c_str(), "rb")) {
    for (size_t i = 0; i < poses.size(); ++i) {
      cv::Mat m(K.height, K.width, CV_8U);
      if (std::fread(m.data, 1, frame_bytes, f) != frame_bytes) break;
      out.push_back(m);
    }
    std::fclose(f);
    if (out.size() == poses.size()) return out;
    out.clear();
  }
#endif
  const auto scene = trailscope::testing::make_corridor_scene(scene_seed);
  for (const Eigen::Isometry3d& T : poses)
    out.push_back(trailscope::testing::render_rects(scene, K, T).grey);
#ifdef TRAILSCOPE_BINARY_DIR
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  if (FILE* f = std::fopen(tmp.c_str(), "wb")) {
    bool ok = true;
    for (const cv::Mat& m : out) ok &= std::fwrite(m.data, 1, frame_bytes, f) == frame_bytes;
    ok &= std::fclose(f) == 0;
    if (ok)
      std::filesystem::rename(tmp, file, ec);
    else
      std::filesystem::remove(tmp, ec);
  }
#endif
  return out;
}

// Exact depth of one view (rendered on demand: tests need it only at keyframes).
inline cv::Mat RenderDepth(const Eigen::Isometry3d& T_world_cam, uint32_t scene_seed = 3) {
  static std::map<uint32_t, std::vector<trailscope::testing::TexturedRect>> scenes;
  auto it = scenes.find(scene_seed);
  if (it == scenes.end())
    it = scenes.emplace(scene_seed, trailscope::testing::make_corridor_scene(scene_seed)).first;
  return trailscope::testing::render_rects(it->second, Pinhole(), T_world_cam).depth;
}

}  // namespace trailscope::depth_sfm::testing
