// Test helper: renders a synthetic corridor flight once (cached per process) and runs an LsdSlam
// over it, collecting poses, states and keyframe snapshots for assertions.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "synthetic_sequence.h"
#include "trailscope/depth_lsd/lsd_slam.h"
#include "trailscope/eval/absolute_trajectory_error.h"

namespace trailscope::depth_lsd::testing {

// Frames are rendered on first use (ctest runs every test case in its own process).
struct Sequence {
  ts::PinholeK k;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<ts::TexturedRect> scene;
  mutable std::vector<std::unique_ptr<ts::RenderedView>> cache;
  const ts::RenderedView& view(size_t i) const {
    if (!cache[i])
      cache[i] = std::make_unique<ts::RenderedView>(ts::render_rects(scene, k, poses[i]));
    return *cache[i];
  }
  size_t size() const { return poses.size(); }
};

inline const Sequence& CorridorSequence(int width, int height, int frames, double length,
                                        uint32_t scene_seed = 7) {
  static std::map<std::string, std::unique_ptr<Sequence>> cache;
  const std::string key = std::to_string(width) + "x" + std::to_string(height) + "_" +
                          std::to_string(frames) + "_" + std::to_string(length) + "_" +
                          std::to_string(scene_seed);
  auto it = cache.find(key);
  if (it != cache.end()) return *it->second;
  auto s = std::make_unique<Sequence>();
  s->k = MakeK(width, height);
  s->poses = CorridorFlight(frames, length);
  s->scene = ts::make_corridor_scene(scene_seed, 512);
  s->cache.resize(s->poses.size());
  return *(cache[key] = std::move(s));
}

struct RunOutput {
  std::vector<TrackResult> results;
  std::map<int, KeyframeSnapshot> latest;  // latest snapshot of each keyframe
  int lost = 0, keyframes = 0;
  bool revisions_monotonic = true, final_never_changed = true;
};

inline void Collect(LsdSlam& slam, const TrackResult& r, RunOutput* out,
                    std::map<int, bool>* finals) {
  if (r.state == TrackingState::kLost) ++out->lost;
  for (int id : r.changed_keyframes) {
    KeyframeSnapshot s = slam.Snapshot(id);
    auto it = out->latest.find(id);
    if (it != out->latest.end() && s.revision <= it->second.revision)
      out->revisions_monotonic = false;
    if ((*finals)[id]) out->final_never_changed = false;
    if (s.is_final) (*finals)[id] = true;
    out->latest[id] = std::move(s);
  }
  out->results.push_back(r);
}

inline RunOutput RunSequence(const Sequence& seq, const LsdOptions& o, uint64_t seed,
                             int max_frames = -1) {
  LsdSlam slam(o, ToIntrinsics(seq.k), seed);
  RunOutput out;
  std::map<int, bool> finals;
  const int n =
      max_frames > 0 ? std::min<int>(max_frames, seq.size()) : static_cast<int>(seq.size());
  for (int i = 0; i < n; ++i) {
    const TrackResult r = slam.Process(seq.view(i).grey, static_cast<int64_t>(i) * 33333333, i);
    Collect(slam, r, &out, &finals);
  }
  out.keyframes = slam.num_keyframes();
  return out;
}

// ATE of the frames with a valid pose against ground truth, after Sim(3) alignment.
inline eval::AteResult Ate(const Sequence& seq, const RunOutput& run) {
  std::vector<Vec3> est, gt;
  for (const TrackResult& r : run.results) {
    if (!r.pose_valid) continue;
    est.push_back(r.T_world_cam.translation());
    gt.push_back(seq.poses[r.seq].translation());
  }
  return eval::AteOfPositions(est, gt);
}

struct DepthAccuracy {
  double median_rel_error_per_kf_scale = 1e9;  // median over keyframes of per-keyframe medians
  double median_rel_error_global_scale = 1e9;  // using the trajectory alignment's scale
  double mean_coverage = 0;                    // fraction of image pixels with an estimate
  int keyframes = 0;
};

inline DepthAccuracy KeyframeDepthAccuracy(const Sequence& seq, const RunOutput& run,
                                           const eval::AteResult& al) {
  DepthAccuracy a;
  std::vector<double> e_kf, e_gl;
  double cov = 0;
  for (const auto& [id, s] : run.latest) {
    if (id == 0) continue;  // random initial depth
    const cv::Mat gt = InverseDepth(seq.view(s.seq).depth);
    const double sc = MedianScale(s.idepth, gt);
    e_kf.push_back(MedianRelativeError(s.idepth, gt, sc));
    // World idepth = idepth / s_kf; ground truth = world / s_align.
    e_gl.push_back(
        MedianRelativeError(s.idepth, gt, 1.0 / (s.T_world_cam.scale() * al.alignment.scale)));
    cov += s.coverage;
    ++a.keyframes;
  }
  if (a.keyframes == 0) return a;
  auto med = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  a.median_rel_error_per_kf_scale = med(e_kf);
  a.median_rel_error_global_scale = med(e_gl);
  a.mean_coverage = cov / a.keyframes;
  return a;
}

}  // namespace trailscope::depth_lsd::testing
