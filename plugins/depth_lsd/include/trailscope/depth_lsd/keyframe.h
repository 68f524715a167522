// A keyframe: its image pyramid, semi-dense depth map, Sim(3) pose and bookkeeping (revisions, the
// final flag), plus the snapshot handed to consumers.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>

#include "trailscope/depth_lsd/depth_map.h"
#include "trailscope/depth_lsd/image_pyramid.h"
#include "trailscope/depth_lsd/lie.h"
#include "trailscope/depth_lsd/tracking_reference.h"

namespace trailscope::depth_lsd {

struct Keyframe {
  int id = -1;
  int seq = -1;
  int64_t t_ns = 0;
  cv::Mat input_grey;    // CV_8U source frame, the input's size
  cv::Mat grey;          // its work window (a view of input_grey)
  ImagePyramid pyramid;  // level 0 released once the keyframe is no longer active
  DepthMap depth;        // hypotheses released once final (the images below stay)
  Sim3 T_world_kf;
  int revision = 0;
  bool is_final = false;
  int frames_tracked = 0;  // frames tracked against it while active
  int depth_updates = 0;
  double mean_idepth = 1.0;  // of the current depth map (keyframe score)
  std::shared_ptr<const TrackingReference> ref;
  cv::Mat final_idepth, final_var;  // kept after the hypotheses are released
};

// What a consumer receives for one keyframe revision (conventions.md: Keyframe packet).
struct KeyframeSnapshot {
  int id = -1;
  int revision = 0;
  bool is_final = false;
  int seq = -1;
  int64_t t_ns = 0;
  Sim3 T_world_cam;  // the keyframe camera in the world (monocular scale)
  // Images at the input's size (NaN outside the work window).
  cv::Mat
      idepth;  // CV_32F, keyframe units (divide by T_world_cam.scale() for world units), NaN = none
  cv::Mat variance;     // CV_32F, of idepth, NaN = none
  cv::Mat grey;         // CV_8U, the whole frame
  double coverage = 0;  // fraction of the input's pixels with an estimate
  int points = 0;
};

}  // namespace trailscope::depth_lsd
