// The records of a run's outputs, as docs/conventions.md ("Run outputs") defines them. Numbers that
// the file holds as null (NaN when written) read back as NaN; objects that are null or missing
// are std::nullopt.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "trailscope/types/depth_density.h"
#include "trailscope/types/ground_plane.h"
#include "trailscope/types/sim3.h"
#include "trailscope/types/tracking_state.h"
#include "trailscope/types/validation_status.h"

namespace trailscope::records {

// `ground` {valid, n [x, y, z], d, pitch_rad, roll_rad, horizon_row, age_frames[, reason]}.
struct GroundRecord {
  bool valid = false;
  GroundPlane plane;  // n, d
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double horizon_row = 0.0;
  int64_t age_frames = 0;
  std::string reason;  // why there is no valid plane; written only when not valid and not empty
};

// `trail` {valid, centroid [u, v], bbox [x, y, w, h], direction_rad, peak, area_px,
// obstacles_seq}.
struct TrailRecord {
  bool valid = false;
  std::array<double, 2> centroid{};
  std::array<double, 4> bbox{};
  double direction_rad = 0.0;
  double peak = 0.0;
  double area_px = 0.0;
  // data_seq of the obstacle mask the detector used (the seq of the keyframe that made it); -1
  // (null in the file; missing in files written before it) when it used none.
  int64_t obstacles_seq = -1;
};

// `validation` {status, confidence, conflict_fraction}.
struct ValidationRecord {
  ValidationStatus status = ValidationStatus::kNo3d;
  double confidence = 0.0;
  double conflict_fraction = 0.0;
};

// One line of frames.jsonl. `seq`, `t_ns` and `keyframe` are required; the other members may be
// missing or null.
struct FrameRecord {
  int64_t seq = 0;
  int64_t t_ns = 0;
  bool keyframe = false;
  std::optional<TrackingState> tracking;
  std::optional<Sim3> pose;  // `pose` {t, q [x, y, z, w], s}: T_world_cam
  std::optional<GroundRecord> ground;
  std::optional<TrailRecord> trail;
  std::optional<ValidationRecord> validation;
  std::map<std::string, double> timings_ms;  // node id → ms
};

// One line of keyframes.jsonl (one keyframe revision).
struct KeyframeRecord {
  int64_t id = 0;
  int64_t revision = 0;
  bool final = false;
  int64_t seq = 0;
  int64_t t_ns = 0;
  std::optional<Sim3> pose;  // `pose` {t, q [x, y, z, w], s}: T_world_cam
  DepthDensity density = DepthDensity::kSemiDense;
  int64_t points = 0;
  double coverage = 0.0;  // fraction of pixels with depth
};

// One internal stage of a node (`trailscope run --profile`): how often the node timed it and how
// long it took, in the node's own clock (depth_lsd and ground_ransac: thread CPU ms).
struct StageTimingRecord {
  int64_t calls = 0;
  double mean_ms = 0.0;
  double total_ms = 0.0;
};

// summary.json's per-node counts and timing.
struct NodeTimingRecord {
  std::string node;  // the node's class ("depth_lsd"); optional in the file
  int64_t calls = 0;
  int64_t errors = 0;   // optional in the file (0 when missing)
  int64_t dropped = 0;  // optional in the file (0 when missing)
  double mean_ms = 0.0;
  double p50_ms = 0.0;
  double p95_ms = 0.0;
  double max_ms = 0.0;
  // From the frame's arrival to the node's output; optional in the file (0 when missing).
  double latency_p50_ms = 0.0;
  double latency_p95_ms = 0.0;
  // --profile: the node's internal stages by name; optional in the file (written when not empty).
  std::map<std::string, StageTimingRecord> stages;
};

struct SummaryRecord {
  int64_t frames = 0;
  int64_t keyframes = 0;
  int64_t dropped = 0;
  double wall_s = 0.0;
  bool ok = true;     // optional in the file (true when missing)
  std::string error;  // written only when not ok
  std::map<std::string, NodeTimingRecord> nodes;
};

}  // namespace trailscope::records
