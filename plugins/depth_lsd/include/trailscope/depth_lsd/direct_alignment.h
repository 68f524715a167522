// Direct image alignment (ECCV14 §3.1/3.3): SE(3) of a frame against a keyframe's semi-dense
// inverse depth, and Sim(3) between two keyframes with photometric and inverse-depth residuals.
// Coarse to fine, Levenberg–Marquardt, residual weight 1/(σ_I² + σ_d²·(∂r/∂d)²) and Huber.
#pragma once

#include <array>
#include <string>

#include "trailscope/depth_lsd/image_pyramid.h"
#include "trailscope/depth_lsd/lie.h"
#include "trailscope/depth_lsd/options.h"
#include "trailscope/depth_lsd/tracking_reference.h"

namespace trailscope::depth_lsd {

struct AlignmentStats {
  int total = 0;  // reference points on the level
  int used = 0;   // projected inside the image
  int good = 0;   // used with a small normalised residual
  int bad = 0;
  double error = 0;  // mean robust cost of the used residuals
  double good_ratio() const {
    return good + bad > 0 ? static_cast<double>(good) / (good + bad) : 0.0;
  }
  double usage() const { return total > 0 ? static_cast<double>(used) / total : 0.0; }
};

struct SE3AlignmentResult {
  SE3 T_frame_ref;  // maps keyframe points into the frame
  bool good = false;
  std::string reason;    // why it stopped / failed
  AlignmentStats stats;  // on the finest level at the final pose
  int finest_level_pixels = 0;
  std::array<int, kPyramidLevels> iterations{};
};

// Tracks `frame` against `ref`, starting from `init` (T_frame_ref). Deterministic, single-threaded.
SE3AlignmentResult AlignSE3(const TrackingReference& ref, const ImagePyramid& frame,
                            const SE3& init, const TrackerOptions& options,
                            double camera_pixel_noise);

struct Sim3AlignmentResult {
  Sim3 S_target_source;  // maps source keyframe points into the target keyframe
  bool good = false;
  std::string reason;
  AlignmentStats stats;
  int depth_residuals = 0;
  std::array<int, kPyramidLevels> iterations{};
};

// Aligns the source keyframe's points with the target keyframe's image and inverse depth.
Sim3AlignmentResult AlignSim3(const TrackingReference& source, const TrackingReference& target,
                              const Sim3& init, const TrackerOptions& tracker,
                              const GraphOptions& graph, double camera_pixel_noise);

}  // namespace trailscope::depth_lsd
