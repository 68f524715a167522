// ground_ransac's algorithm core: keyframes in, ground plane + camera attitude + obstacle masks
// out, and per-frame re-projection of the latest obstacles (beyond the paper). Framework-free: the
// node adapter maps the SDK's Keyframe / CameraPose packets onto KeyframeView / Similarity3 and the
// results onto GroundEstimate / ObstacleMask / PointCloud packets.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "trailscope/ground_ransac/geometry.h"
#include "trailscope/ground_ransac/ground_segmenter.h"
#include "trailscope/ground_ransac/keyframe_accumulator.h"
#include "trailscope/ground_ransac/keyframe_cloud.h"
#include "trailscope/ground_ransac/keyframe_view.h"
#include "trailscope/ground_ransac/obstacle_mask.h"

namespace trailscope::ground_ransac {

struct GroundRansacOptions {
  BackProjectionOptions backprojection;
  AccumulatorOptions accumulator;
  SegmenterOptions segmenter;
  MaskOptions mask;

  bool IsValid(std::string* error) const;
};

// CPU time of the calling thread per stage, ms (robust to machine load; see src/stage_clock.h).
struct StageTimings {
  double backproject_ms = 0;  // keyframe → points (confidence + support tests)
  double accumulate_ms = 0;   // insert + union moved into the current camera
  SegmentationTimings segmentation;
  double mask_ms = 0;
  double total_ms = 0;
};

struct GroundResult {
  bool valid = false;
  std::string reason;  // why it is (in)valid, with numbers
  GroundStatus status = GroundStatus::kTooFewPoints;
  int64_t keyframe_id = -1;  // -1 for ProcessCloud
  int revision = 0;
  InsertOutcome insert_outcome = InsertOutcome::kAdded;
  std::vector<int64_t> keyframes_used;  // ids whose clouds formed the union, oldest first
  BackProjectionStats backprojection;
  int accumulated_points = 0;

  GroundPlane plane;                // current keyframe's camera frame (valid only if `valid`)
  CameraAttitude attitude;          // pitch, roll, horizon row (valid only if `valid`)
  ObstacleMask mask;                // rendered when valid and a camera is known; empty otherwise
  SegmentationResult segmentation;  // counts, γ, labelled cloud, obstacle points
  StageTimings timings;
};

struct FrameMaskResult {
  bool valid = false;
  std::string reason;
  int64_t source_keyframe_id = -1;  // the keyframe whose obstacles were re-projected
  GroundPlane plane;                // the ground plane moved into this frame's camera
  CameraAttitude attitude;
  ObstacleMask mask;
  int points = 0;   // obstacle points carried
  double ms = 0.0;  // CPU time taken (thread CPU clock)
};

class GroundRansac {
 public:
  // Throws std::invalid_argument on invalid options. `seed` drives RANSAC (conventions.md: derive
  // it from the graph seed and the node id).
  GroundRansac(const GroundRansacOptions& options, uint64_t seed);

  // Adds (or revises) a keyframe, segments the union of the last n keyframes in this keyframe's
  // camera frame and renders its obstacle mask. Algorithm outcomes are in the result; malformed
  // input throws std::invalid_argument.
  GroundResult ProcessKeyframe(const KeyframeView& keyframe);
  // Adds (or revises) a keyframe in the accumulator without segmenting: for revisions that arrive
  // faster than segmentation is worth running (LSD-style sources revise the active keyframe every
  // frame).
  InsertOutcome AddKeyframe(const KeyframeView& keyframe);

  // A plain cloud from anywhere (camera coordinates, or any frame with options.segmenter.up_axis):
  // no accumulation; the mask is rendered only when `camera` is given. Does not change the state
  // used by ReprojectForFrame.
  GroundResult ProcessCloud(const std::vector<Eigen::Vector3f>& points, DepthDensity density,
                            const std::optional<PinholeCamera>& camera = std::nullopt);

  // Carries the obstacle points of the latest valid keyframe result into the camera of a tracked
  // frame (T_world_cam of that frame, same world as the keyframes) and re-projects them.
  FrameMaskResult ReprojectForFrame(const Similarity3& T_world_cam,
                                    const PinholeCamera& camera) const;

  const KeyframeAccumulator& accumulator() const { return accumulator_; }
  const GroundRansacOptions& options() const { return options_; }

 private:
  // The latest valid ground normal moved into a keyframe's camera (for the kHeight confidence
  // rule of the back-projection); empty before the first plane.
  std::optional<Eigen::Vector3d> GroundNormalHint(const Similarity3& T_world_cam) const;
  // `keyframe`: the segmented keyframe (its depth shows where the mask's footprints overhang).
  GroundResult Finish(GroundResult result, const std::optional<PinholeCamera>& camera,
                      const KeyframeView* keyframe = nullptr);

  GroundRansacOptions options_;
  KeyframeAccumulator accumulator_;
  GroundSegmenter segmenter_;
  std::vector<Eigen::Vector3f> union_;  // the accumulated cloud, its memory reused per keyframe
  std::mt19937_64 rng_;

  // Latest valid keyframe result, in world coordinates, for per-frame re-projection.
  struct WorldObstacles {
    int64_t keyframe_id = -1;
    std::vector<Eigen::Vector3f> points_world;
    double footprint_world = 0.0;  // voxel leaf in world units
    GroundPlane plane_world;
  };
  std::optional<WorldObstacles> latest_;
};

}  // namespace trailscope::ground_ransac
