// The measures that issue 14's benchmark scenarios are frozen against, shared by their tests
// (benchmark_scenarios_test.cpp) and the measuring tool (scenario_stats.cpp):
// - the fixed bottom-centre region's hit rate on `wander`, by eval's trail-success rule
//   (TrailSuccessEvaluator's baseline, the code `trailscope eval` reports with);
// - the luma rule of `litter`: the mean luma of the trail pixels of the image's lower half is no
//   higher than that of the other ground pixels there.
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "trailscope/trailsim/renderer.h"
#include "trailscope/trailsim/world.h"

namespace trailscope::trailsim::testing {

// Pixels whose visible surface is the terrain: the 3-D point of their depth lies on the height
// field (within 1 cm per metre of depth, the renderer's Newton tolerance with margin).
inline cv::Mat GroundPixels(const World& w, const PinholeCamera& cam, const RenderedFrame& f) {
  cv::Mat ground(f.depth_m.size(), CV_8U, cv::Scalar(0));
  const Eigen::Matrix3d R = f.T_world_cam.linear();
  const Eigen::Vector3d o = f.T_world_cam.translation();
  for (int v = 0; v < f.depth_m.rows; ++v)
    for (int u = 0; u < f.depth_m.cols; ++u) {
      const float z = f.depth_m.at<float>(v, u);
      if (!(z > 0)) continue;
      const Eigen::Vector3d X((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
      const Eigen::Vector3d p = R * X + o;
      const double h = w.height(static_cast<float>(p.x()), static_cast<float>(p.y()));
      if (std::abs(p.z() - h) < 0.01 * (1 + z)) ground.at<uint8_t>(v, u) = 255;
    }
  return ground;
}

struct LumaComparison {
  bool defined = false;  // the lower half holds trail pixels and other ground pixels
  double trail = NAN;    // mean luma (BT.601 grey of `bgr`) of the trail pixels of the lower half
  double other = NAN;    // ... of the other ground pixels of the lower half
  bool trail_not_brighter() const { return defined && trail <= other; }
};

// `bgr`: the frame as a detector sees it (after image effects).
inline LumaComparison CompareTrailLuma(const World& w, const PinholeCamera& cam,
                                       const RenderedFrame& f, const cv::Mat& bgr) {
  const cv::Rect lower(0, f.trail_mask.rows / 2, f.trail_mask.cols,
                       f.trail_mask.rows - f.trail_mask.rows / 2);
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  const cv::Mat trail = f.trail_mask(lower);
  const cv::Mat other = GroundPixels(w, cam, f)(lower) & ~trail;
  LumaComparison c;
  if (cv::countNonZero(trail) == 0 || cv::countNonZero(other) == 0) return c;
  c.defined = true;
  c.trail = cv::mean(grey(lower), trail)[0];
  c.other = cv::mean(grey(lower), other)[0];
  return c;
}

}  // namespace trailscope::trailsim::testing
