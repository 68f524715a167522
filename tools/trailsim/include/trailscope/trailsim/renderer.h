// CPU ray caster: every pixel's ray is intersected exactly with the terrain height field and the
// scene's analytic primitives (pinhole model, pixel (u, v) -> ray K^-1 (u, v, 1)), so depth, pose
// and image agree exactly. Objects are drawn through their projected bounding boxes into a
// z-buffer; shading is deferred to the visible surface only.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "trailscope/trailsim/flight.h"
#include "trailscope/trailsim/pinhole_camera.h"
#include "trailscope/trailsim/world.h"

namespace trailscope::trailsim {

struct RenderedFrame {
  int index = 0;
  double t_s = 0;
  cv::Mat bgr;            // CV_8UC3, noise-free (effects are applied separately)
  cv::Mat depth_m;        // CV_32F, depth along the optical axis (z), 0 = no surface (sky)
  cv::Mat trail_mask;     // CV_8U, 255 = visible trail surface
  cv::Mat obstacle_mask;  // CV_8U, 255 = surface more than obstacle_height_m above the local ground
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
  GroundTruthPlane ground;
};

class Renderer {
 public:
  // Keeps a reference to `world`: it must outlive the renderer.
  Renderer(const World& world, const PinholeCamera& camera);

  // Frame `index` of the flight (t = index / fps).
  RenderedFrame render(int index) const;
  // A frame from an arbitrary pose (t_s is only recorded).
  RenderedFrame render_pose(const Eigen::Isometry3d& T_world_cam, double t_s, int index = 0) const;

  const PinholeCamera& camera() const { return camera_; }
  const World& world() const { return world_; }

 private:
  const World& world_;
  PinholeCamera camera_;
  std::vector<uint8_t> gamma_lut_;  // linear intensity -> sRGB-ish 8-bit
};

}  // namespace trailscope::trailsim
