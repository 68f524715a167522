// Shared pieces of the real-video tests of the depth sources (issue 22): a trailsim flight at 10 Hz
// with the effects real cameras add, and a run's summary (states after the first ok, ATE over the
// ok frames with one Sim(3), exact stamps). Needs trailscope_sim for the flight.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/pinhole_camera.h"
#include "trailscope/trailsim/renderer.h"
#include "trailscope/trailsim/scenario_params.h"
#include "trailscope/trailsim/world.h"

namespace trailscope::testing {

// Every `step`-th frame of a 50 fps trailsim flight, grey, with motion blur, auto-exposure
// changes, sensor noise and JPEG (trailsim's --blur/--exposure/--noise/--jpeg).
struct Flight {
  std::vector<cv::Mat> grey;
  std::vector<int64_t> t_ns;
  std::vector<Eigen::Vector3d> centre;  // ground-truth camera centres
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

inline Flight RenderRealisticFlight(const std::string& scenario, uint64_t seed, int fed_frames,
                                    int step, int width, int height) {
  trailsim::ScenarioParams p = trailsim::scenario_by_name(scenario);
  p.effects.motion_blur = 0.5;         // 10 ms exposure
  p.effects.exposure_variation = 0.3;  // +-30% auto-exposure swings
  p.effects.noise_sigma = 3.0;
  p.effects.jpeg_quality = 80;
  const int frames = (fed_frames - 1) * step + 1;
  const trailsim::World world = trailsim::make_world(p, seed, frames);
  const trailscope::PinholeCamera cam = trailsim::camera_for_size(width, height);
  const trailsim::Renderer renderer(world, cam);
  Flight f;
  f.fx = cam.fx, f.fy = cam.fy, f.cx = cam.cx, f.cy = cam.cy;
  f.width = cam.width, f.height = cam.height;
  for (int i = 0; i < frames; i += step) {
    trailsim::RenderedFrame r = renderer.render(i);
    trailsim::apply_image_effects(renderer, r, &r.bgr);
    cv::Mat g;
    cv::cvtColor(r.bgr, g, cv::COLOR_BGR2GRAY);
    f.grey.push_back(g);
    f.t_ns.push_back(std::llround(r.t_s * 1e9));
    f.centre.push_back(r.T_world_cam.translation());
  }
  return f;
}

// What a run did, frame by frame.
struct RunSummary {
  int frames = 0, ok = 0, lost = 0, initializing = 0;
  int first_ok = -1;                     // index of the first ok frame (-1: never)
  int ok_after = 0;                      // ok frames from the first ok on
  int after = 0;                         // frames from the first ok on
  std::vector<Eigen::Vector3d> est, gt;  // the ok frames' centres and their ground truth
  double ok_fraction_after() const { return after > 0 ? static_cast<double>(ok_after) / after : 0; }
  void Add(const std::string& state, const Eigen::Vector3d* est_centre,
           const Eigen::Vector3d* gt_centre) {
    const bool is_ok = state == "ok";
    ok += is_ok, lost += state == "lost", initializing += state == "initializing";
    if (is_ok && first_ok < 0) first_ok = frames;
    if (first_ok >= 0) ++after, ok_after += is_ok;
    ++frames;
    if (is_ok && est_centre && gt_centre) est.push_back(*est_centre), gt.push_back(*gt_centre);
  }
};

}  // namespace trailscope::testing
