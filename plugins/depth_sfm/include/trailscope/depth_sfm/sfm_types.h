// Result types of the sparse SfM core: what the node adapter turns into CameraPose and Keyframe
// packets (architecture.md "Data on the wire"), with the same fields as the semi-dense source.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "trailscope/types/depth_density.h"
#include "trailscope/types/sim3.h"
#include "trailscope/types/tracking_state.h"

namespace trailscope::depth_sfm {

// One revision of a keyframe's depth, immutable once emitted (the images are not shared with the
// core's state). Revision 0 is the first emission; a new revision follows every bundle adjustment
// that moved the keyframe or its points; `final` is set on the last one, when the keyframe leaves
// the bundle-adjustment window (or the map is reset).
struct KeyframeSnapshot {
  int64_t id = 0;
  int revision = 0;
  bool final = false;
  int seq = 0;
  int64_t t_ns = 0;
  int map_id = 0;    // increments at every re-initialisation: poses of different maps
                     // live in frames that are only roughly aligned (see SparseSfm docs)
  Sim3 T_world_cam;  // scale 1: each map fixes its scale once (median scene depth 1)
  DepthDensity density = DepthDensity::kSparse;
  cv::Mat inverse_depth;  // CV_32F, image-sized: 1/z at the feature pixels, NaN elsewhere
  cv::Mat variance;       // CV_32F, image-sized: variance of inverse_depth, NaN elsewhere
  cv::Mat grey;           // CV_8U source image of the keyframe
  int points = 0;         // pixels with an estimate
};

// Wall time of each stage of process(), in milliseconds.
struct StageTimings {
  double pyramid_ms = 0;   // image pyramid
  double tracking_ms = 0;  // KLT feature tracking
  double pose_ms = 0;      // absolute pose RANSAC + motion-only refinement
  double init_ms = 0;      // two-view initialisation (relative pose, triangulation, first BA)
  double mapping_ms = 0;   // new keyframe: triangulation, detection, culling, snapshots
  double ba_ms = 0;        // local bundle adjustment
  double snapshot_ms = 0;  // keyframe snapshots (inverse depth / variance images) emitted
  double total_ms = 0;
};

// SparseSfm's mapping thread, counted since StartMappingThread().
struct MappingCounts {
  int64_t jobs = 0;           // bundle adjustments (with culling and snapshots) run on the thread
  int64_t deferred = 0;       // frames that wanted a keyframe while the thread was busy
  int64_t culled_tracks = 0;  // live tracks dropped when a job's map came back (points culled)
};

struct FrameResult {
  int seq = 0;
  int64_t t_ns = 0;
  TrackingState state = TrackingState::kInitializing;
  // Pose of this frame. Valid only when state == kOk; otherwise the last good pose (or identity),
  // for display, and pose_valid is false.
  Sim3 T_world_cam;
  bool pose_valid = false;
  int map_id = 0;
  bool is_new_keyframe = false;
  int64_t keyframe_id = -1;                 // id of the keyframe made at this frame, -1 if none
  std::vector<KeyframeSnapshot> keyframes;  // new and changed keyframe revisions
  int tracked_features = 0;                 // live KLT tracks after this frame
  int tracked_points = 0;                   // of those, tracks attached to map points
  int pose_inliers = 0;                     // absolute-pose inliers after refinement
  std::string reason;  // why the state is what it is (e.g. "too few PnP inliers: 12 < 30")
  StageTimings timings;
};

}  // namespace trailscope::depth_sfm
