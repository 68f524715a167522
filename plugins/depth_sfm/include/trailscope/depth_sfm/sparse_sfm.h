// SparseSfm: the sparse structure-from-motion depth source (algorithms.md "depth_sfm"), free of any
// framework. One instance per video stream; no global state (any number of instances may live in
// one process) and deterministic: the same options, seed and frames give bit-identical results.
//
// Per frame:
//  1. KLT-track the live features (FeatureTracker), seeded by a constant-velocity prediction.
//  2. No map yet: two-view initialisation against a reference frame (5-point RANSAC in OpenGV,
//     triangulation, parallax test, BA of the two keyframes). Map scale: median depth 1.
//  3. Map: absolute pose (Kneip P3P / EPnP in OpenGV's RANSAC) on the tracks attached to map
//  points,
//     motion-only Gauss-Newton refinement; a keyframe when the parallax since the last keyframe or
//     the loss of tracked points says so.
//  4. Keyframe: triangulate matured tracks, detect new FAST corners in empty buckets, local BA of
//     the newest keyframes (Ceres, Huber), cull observations / points, emit snapshots of the
//     keyframes that changed (new revision) or left the window (final).
//  5. Tracking fails for MapOptions::reinit_after_lost_frames frames in a row (or nothing is left
//  to
//     track): the map is closed (its keyframes emitted final) and a new initialisation starts. The
//     new map is anchored at the last good pose and scaled to the old map's median depth at its
//     last keyframe - an approximate continuation, not a relocalisation; map_id tells maps apart.
//
// With StartMappingThread() (--realtime) step 4's bundle adjustment, culling and snapshots run on
// a thread of their own, on a copy of the map; Process() then only tracks (steps 1-3 and a
// keyframe's triangulation and new corners, the cheap part) and takes the thread's map back at
// the start of the next call. Without it (replay) everything runs inline, in the order above.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "trailscope/depth_sfm/intrinsics.h"
#include "trailscope/depth_sfm/sfm_options.h"
#include "trailscope/depth_sfm/sfm_types.h"

namespace trailscope::depth_sfm {

class SparseSfm {
 public:
  // Throws std::invalid_argument when options or intrinsics are invalid (with IsValid's message).
  SparseSfm(const SfmOptions& options, const PinholeCamera& intrinsics, uint64_t seed);
  ~SparseSfm();
  SparseSfm(SparseSfm&&) noexcept;
  SparseSfm& operator=(SparseSfm&&) noexcept;

  // One frame: CV_8UC1 of the intrinsics' size (else std::invalid_argument). The image is copied.
  FrameResult Process(const cv::Mat& grey, int64_t t_ns, int seq);

  // End of stream: the final revision of every keyframe not yet emitted final (with a mapping
  // thread: first what its last job emitted; the thread is stopped).
  std::vector<KeyframeSnapshot> Finish();

  // Mapping on a thread of its own. One job at a time: a keyframe wanted while the thread is busy
  // is made at the first frame after the thread is done that still wants one (counted in
  // MappingCounts::deferred). A job's keyframe revisions come out in the FrameResult::keyframes of
  // the Process() call that takes its map back (or from Finish()). A keyframe frame's own pose is
  // the one tracking gave it, before bundle adjustment refines the keyframe. `before_job` (may be
  // empty) runs on the thread before each job: tests hold the thread with it.
  void StartMappingThread(std::function<void()> before_job = {});
  // Waits for the job in flight, joins; its map is taken back (its revisions come out in the next
  // Process() or Finish()). Later frames are processed inline.
  void StopMappingThread();
  // Blocks until the job in flight (if any) is done; the next Process() takes it (tests).
  void WaitUntilMapped();
  MappingCounts mapping_counts() const;

  // Introspection (tests, diagnostics).
  int NumKeyframes() const;  // keyframes of the current map
  int NumMapPoints() const;  // points of the current map
  int MapId() const;         // -1 before the first map
  const SfmOptions& options() const;
  const PinholeCamera& intrinsics() const;

 private:
  struct State;
  struct Mapper;
  std::unique_ptr<State> s_;
  std::unique_ptr<Mapper> m_;  // null without a mapping thread
};

}  // namespace trailscope::depth_sfm
