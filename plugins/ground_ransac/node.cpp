// ground_ransac node: keyframe depth -> accumulated cloud -> ground plane, camera attitude and
// obstacle masks (the GroundRansac core), and on every frame between keyframes the latest obstacles
// carried into the current camera with the tracked pose (beyond the paper), so the detector's mask
// fits its frame.
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <vector>

#include "trailscope/ground_ransac/ground_ransac.h"
#include "trailscope/ground_ransac/revision_schedule.h"

namespace trailscope::ground_ransac {
namespace {

using O = GroundRansacOptions;

const OptionBinder<O>& binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    b.real(
        "max_relative_depth_variance",
        [](O& o) -> double& { return o.backprojection.max_relative_depth_variance; }, 0, 1e6,
        "skip pixels with sigma^2*d^4/D^2 above this (1e-3)");
    b.choice(
        "confidence_rule",
        [](O& o) -> BackProjectionOptions::ConfidenceRule& {
          return o.backprojection.confidence_rule;
        },
        std::vector<std::pair<std::string, BackProjectionOptions::ConfidenceRule>>{
            {"height", BackProjectionOptions::ConfidenceRule::kHeight},
            {"depth", BackProjectionOptions::ConfidenceRule::kDepth}},
        "the variance test bounds the height error above the last ground plane (default) or the "
        "depth error (the paper's)");
    b.flag(
        "neighbour_support",
        [](O& o) -> bool& { return o.backprojection.neighbour_support_for_semi_dense; },
        "semi-dense keyframes: require LSD-style neighbour support");
    b.integer(
        "min_neighbour_support",
        [](O& o) -> int& { return o.backprojection.min_neighbour_support; }, 0, 9,
        "of the 9 pixels of a 3x3 window, this many within 2 sigma (7)");
    b.real(
        "support_sigmas", [](O& o) -> double& { return o.backprojection.support_sigmas; }, 0, 100,
        "neighbour support tolerance in sigmas (2)");
    b.integer(
        "keyframes_in_union", [](O& o) -> int& { return o.accumulator.keyframes_in_union; }, 1,
        1000, "accumulate the latest revision of this many keyframes (n = 10)");
    b.integer(
        "ring_capacity", [](O& o) -> int& { return o.accumulator.ring_capacity; }, 1, 1000,
        "keyframes kept in the ring buffer (15)");
    b.choice(
        "units", [](O& o) -> DistanceUnits& { return o.segmenter.units; },
        std::vector<std::pair<std::string, DistanceUnits>>{
            {"relative", DistanceUnits::kRelativeToMedianDepth},
            {"absolute", DistanceUnits::kAbsolute}},
        "distances as fractions of the cloud's median depth (monocular maps; default) or in map "
        "units/metres");
    b.real(
        "voxel_leaf", [](O& o) -> double& { return o.segmenter.voxel_leaf; }, 1e-9, 1e6,
        "voxel grid leaf (0.02)");
    b.integer(
        "max_points_after_voxel", [](O& o) -> int& { return o.segmenter.max_points_after_voxel; },
        100, 10000000, "point budget: the leaf grows until the cloud fits");
    b.choice(
        "neighbour_search", [](O& o) -> NeighbourSearch& { return o.segmenter.neighbour_search; },
        std::vector<std::pair<std::string, NeighbourSearch>>{{"grid", NeighbourSearch::kGrid},
                                                             {"kdtree", NeighbourSearch::kKdTree}},
        "exact grid neighbour search, or PCL's kd-tree (same decisions, slower)");
    b.integer(
        "outlier_neighbours", [](O& o) -> int& { return o.segmenter.outlier_neighbours; }, 1, 1000,
        "statistical outlier removal: k (40)");
    b.real(
        "outlier_stddev_mult", [](O& o) -> double& { return o.segmenter.outlier_stddev_mult; }, 0,
        100, "statistical outlier removal: sigma multiplier (1.0)");
    b.real(
        "don_small_radius", [](O& o) -> double& { return o.segmenter.don_small_radius; }, 1e-9, 1e6,
        "Difference of Normals: small radius (0.02)");
    b.real(
        "don_large_radius", [](O& o) -> double& { return o.segmenter.don_large_radius; }, 1e-9, 1e6,
        "Difference of Normals: large radius (0.06)");
    b.real(
        "max_don", [](O& o) -> double& { return o.segmenter.max_don; }, 0, 1,
        "points with |DoN| below this are on flat surfaces (0.25)");
    b.real(
        "max_normal_angle_deg", [](O& o) -> double& { return o.segmenter.max_normal_angle_deg; }, 0,
        90, "ground candidates: normal within this of up (30)");
    b.real(
        "mount_pitch_deg", [](O& o) -> double& { return o.segmenter.mount_pitch_deg; }, -90, 90,
        "camera mounted looking down by this: tilts 'up' away from -y");
    b.real(
        "plane_eps_angle_deg", [](O& o) -> double& { return o.segmenter.plane_eps_angle_deg; }, 0,
        90, "RANSAC: plane normal within this of up (30)");
    b.real(
        "normal_distance_weight",
        [](O& o) -> double& { return o.segmenter.normal_distance_weight; }, 0, 1,
        "RANSAC: weight of normal agreement (0.1)");
    b.real(
        "distance_threshold", [](O& o) -> double& { return o.segmenter.distance_threshold; }, 1e-9,
        1e6, "RANSAC: inlier distance (0.01)");
    b.integer(
        "ransac_iterations", [](O& o) -> int& { return o.segmenter.max_iterations; }, 1, 1000000,
        "RANSAC iterations (100)");
    b.real(
        "max_plane_tilt_deg", [](O& o) -> double& { return o.segmenter.max_plane_tilt_deg; }, 0, 90,
        "a plane tilted more than this from up is 'too steep'");
    b.real(
        "obstacle_margin", [](O& o) -> double& { return o.segmenter.obstacle_margin; }, 0, 1e6,
        "upsilon: obstacles are above the plane by more than mean inlier distance + this (0.07)");
    b.choice(
        "obstacle_reference",
        [](O& o) -> ObstacleReference& { return o.segmenter.obstacle_reference; },
        std::vector<std::pair<std::string, ObstacleReference>>{
            {"local_ground", ObstacleReference::kLocalGround},
            {"plane", ObstacleReference::kPlane}},
        "obstacle heights above the local ground (default: undulating ground is not an obstacle) "
        "or above the RANSAC plane (the paper's)");
    b.real(
        "local_ground_cell", [](O& o) -> double& { return o.segmenter.local_ground.cell; }, 1e-9,
        1e6, "local ground: grid cell on the plane, in distance units (0.1)");
    b.real(
        "local_ground_quantile", [](O& o) -> double& { return o.segmenter.local_ground.quantile; },
        0, 1, "local ground: quantile of the heights in the 3x3 cells around a point (0.25)");
    b.integer(
        "local_ground_min_points", [](O& o) -> int& { return o.segmenter.local_ground.min_points; },
        1, 1000000,
        "local ground: fewer points in the 3x3 cells and the plane is the reference (10)");
    b.real(
        "local_ground_max_offset",
        [](O& o) -> double& { return o.segmenter.local_ground.max_offset; }, 0, 1e6,
        "local ground: the reference rises at most this above the plane, in distance units (0.1)");
    b.integer(
        "min_points", [](O& o) -> int& { return o.segmenter.min_points; }, 3, 10000000,
        "fewer finite points: 'too few points'");
    b.integer(
        "min_plane_inliers", [](O& o) -> int& { return o.segmenter.min_plane_inliers; }, 3,
        10000000, "RANSAC inliers a plane needs");
    b.real(
        "min_plane_inlier_fraction",
        [](O& o) -> double& { return o.segmenter.min_plane_inlier_fraction; }, 0, 1,
        "and this fraction of the candidates");
    b.real(
        "mask_min_fraction", [](O& o) -> double& { return o.mask.detector_min_fraction; }, 0, 1,
        "an 80x60 cell is an obstacle when more than this fraction of it is (0: any pixel)");
    b.flag(
        "splat_footprint", [](O& o) -> bool& { return o.mask.splat_footprint; },
        "draw each obstacle voxel as its projected footprint, not one pixel");
    b.flag(
        "clear_seen_through", [](O& o) -> bool& { return o.mask.clear_seen_through; },
        "on keyframes, leave out footprint pixels where the keyframe's own depth shows a surface "
        "behind the obstacle");
    b.flag(
        "dense_missing_depth_is_free",
        [](O& o) -> bool& { return o.mask.dense_missing_depth_is_free; },
        "with a dense keyframe, also leave out footprint pixels without depth (nothing in range "
        "there)");
    b.real(
        "seen_through_leaves", [](O& o) -> double& { return o.mask.seen_through_leaves; }, 0, 1e3,
        "how far behind (in voxel leaves, beyond 2 sigma) a seen surface must be to clear a "
        "footprint pixel");
    return b;
  }();
  return b;
}

Similarity3 to_core(const Sim3& s) {
  Similarity3 out;
  out.rotation = s.rotation(), out.translation = s.t, out.scale = s.s;
  return out;
}

class GroundRansacNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr InputPort<trailscope::Keyframe> kKeyframes{"keyframes"};
  static constexpr InputPort<CameraPose> kPoses{"poses"};
  static constexpr OutputPort<GroundEstimate> kGround{"ground"};
  static constexpr OutputPort<trailscope::ObstacleMask> kObstacles{"obstacles"};
  static constexpr OutputPort<PointCloud> kClouds{"clouds"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "ground_ransac";
    c.doc =
        "ground plane, camera pitch/roll and obstacle masks from keyframe depth (PCL); masks "
        "re-projected every frame";
    c.slow = true;
    c.input(kFrames, "every frame (runs the node; the mask is re-projected into it)",
            SyncPolicy::kTrigger);
    c.input(kKeyframes, "keyframe revisions from a depth source", SyncPolicy::kQueue).queue_size =
        256;
    c.input(kPoses, "the tracked pose of each frame", SyncPolicy::kExact);
    c.output(kGround, "the ground plane in the frame's camera, pitch, roll, horizon row");
    c.output(kObstacles, "obstacle mask at frame size and the detector's 80x60");
    c.output(kClouds, "each keyframe's accumulated cloud with ground/obstacle labels");
    c.param_int("segment_every_revisions", 5, 1, 1000000,
                "re-segment a revised keyframe after this many revisions (new and final keyframes "
                "always are)");
    c.param_bool("reproject_every_frame", true,
                 "carry the latest obstacles into every tracked frame (off: keyframe masks only, "
                 "as the paper)");
    binder().declare(&c);
    return c;
  }

  Status configure(const Params& p, NodeContext& ctx) override {
    const O o = binder().apply(p);
    std::string err;
    if (!binder().IsValid(o, p, &err)) return Status::Error(err);
    core_ = std::make_unique<GroundRansac>(o, ctx.seed());
    ctx_ = &ctx;
    reproject_ = p.get_bool("reproject_every_frame");
    RevisionScheduleOptions so;
    so.segment_every_revisions = static_cast<int>(p.get_int("segment_every_revisions"));
    schedule_ = std::make_unique<RevisionSchedule>(so);
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    bool keyframe_here = false;
    // Only the newest revision of each keyframe in the queue matters (a newer one replaces an
    // older).
    // A keyframe it cannot use gets a ground estimate that says why (valid: false), not silence.
    std::map<int64_t, std::shared_ptr<const trailscope::Keyframe>> newest;
    for (const auto& kf : in.queue(kKeyframes)) {
      if (const std::string why = Unusable(*kf); !why.empty()) {
        report_unusable(out, *kf, why);
        continue;
      }
      if (!newest.count(kf->id) || newest[kf->id]->revision <= kf->revision) newest[kf->id] = kf;
    }
    // --realtime: at most one segmentation a call (revision_schedule.h); replay segments every
    // keyframe that needs it.
    std::optional<int64_t> only_id;
    if (ctx_ != nullptr && ctx_->realtime()) {
      std::vector<KeyframeRevision> revisions;
      for (const auto& [id, kf] : newest) revisions.push_back(Revision(*kf));
      only_id = schedule_->NewestNeedingSegmentation(revisions);
    }
    for (const auto& [id, kf] : newest) {
      KeyframeView view;
      view.id = kf->id, view.revision = kf->revision, view.density = kf->density;
      view.inverse_depth = kf->idepth, view.variance = kf->idepth_var;
      view.camera = kf->camera->pinhole(), view.T_world_cam = to_core(kf->T_world_cam);
      if (!schedule_->NeedsSegmentation(Revision(*kf)) || (only_id && id != *only_id)) {
        core_->AddKeyframe(view);
        continue;
      }
      schedule_->MarkSegmented(Revision(*kf), kf->seq, kf->t_ns);
      const GroundResult g = core_->ProcessKeyframe(view);
      log_timings(*kf, g);
      emit_ground(out, *kf, g.valid, g.reason, g.plane, g.attitude,
                  static_cast<int>(g.segmentation.ransac_inliers));
      if (g.valid && !g.mask.binary.empty())
        emit_mask(out, kf->seq, kf->t_ns, kf->seq, kf->t_ns, g.mask, false, frame->bgr.size());
      auto cloud = std::make_shared<PointCloud>();
      cloud->seq = kf->seq, cloud->t_ns = kf->t_ns, cloud->keyframe_id = kf->id,
      cloud->revision = kf->revision;
      for (const auto& lp : g.segmentation.labelled) {
        cloud->points.push_back(lp.position);
        cloud->labels.push_back(lp.label);
      }
      out.emit(kClouds, cloud);
      keyframe_here |= kf->seq == frame->seq;
    }
    auto pose = in.get(kPoses);
    if (!reproject_ || keyframe_here || !pose || pose->tracking != TrackingState::kOk ||
        !frame->camera)
      return Status::Ok();
    const FrameMaskResult f =
        core_->ReprojectForFrame(to_core(pose->T_world_cam), frame->camera->pinhole());
    if (!f.valid) return Status::Ok();
    const auto src = schedule_->KeyframeFrame(f.source_keyframe_id)
                         .value_or(std::make_pair(frame->seq, frame->t_ns));
    auto g = std::make_shared<GroundEstimate>();
    g->seq = frame->seq, g->t_ns = frame->t_ns, g->keyframe_id = f.source_keyframe_id,
    g->valid = true;
    fill_plane(g.get(), f.plane, f.attitude);
    out.emit(kGround, g);
    emit_mask(out, frame->seq, frame->t_ns, src.first, src.second, f.mask, true, frame->bgr.size());
    return Status::Ok();
  }

 private:
  // Why the core cannot take this keyframe (docs/roles.md, "Writing a depth source"), or "".
  static std::string Unusable(const trailscope::Keyframe& kf) {
    if (!kf.camera) return "it has no camera (Keyframe::camera is null)";
    if (kf.idepth.empty()) return "it has no inverse depth (Keyframe::idepth is empty)";
    KeyframeView view;
    view.inverse_depth = kf.idepth, view.variance = kf.idepth_var;
    view.camera = kf.camera->pinhole(), view.T_world_cam = to_core(kf.T_world_cam);
    std::string why;
    return view.IsValid(&why) ? "" : why;
  }

  // The keyframe's ground estimate says valid: false with the reason; the run log says it once,
  // for the first such keyframe (a depth source that breaks the role usually breaks it on all).
  void report_unusable(Outputs& out, const trailscope::Keyframe& kf, const std::string& why) {
    const std::string reason = "keyframe " + std::to_string(kf.id) + " cannot be used: " + why;
    emit_ground(out, kf, false, reason, GroundPlane{}, CameraAttitude{}, 0);
    if (ctx_ != nullptr && !warned_unusable_)
      ctx_->log(LogLevel::kWarning, reason + " (frame " + std::to_string(kf.seq) +
                                        "; later unusable keyframes are not logged, their ground "
                                        "estimates say why)");
    warned_unusable_ = true;
  }

  static KeyframeRevision Revision(const trailscope::Keyframe& kf) {
    return KeyframeRevision{kf.id, kf.revision, kf.final};
  }

  // One debug line per segmented keyframe (`trailscope run --verbose`): points and thread CPU ms
  // of every stage, to see where a slow keyframe spends its time.
  void log_timings(const trailscope::Keyframe& kf, const GroundResult& g) {
    if (ctx_ == nullptr) return;
    const auto& t = g.timings;
    const auto& s = g.segmentation;
    char line[512];
    std::snprintf(
        line, sizeof line,
        "keyframe %lld rev %d: %d points accumulated, %d after voxel (leaf %.4g), %d after "
        "outliers, %d candidates; ms backproject %.2f accumulate %.2f voxel %.2f outliers "
        "%.2f normals %.2f ransac %.2f classify %.2f mask %.2f total %.2f",
        static_cast<long long>(kf.id), static_cast<int>(kf.revision), g.accumulated_points,
        s.after_voxel, s.effective_leaf, s.after_outliers, s.ground_candidates, t.backproject_ms,
        t.accumulate_ms, t.segmentation.voxel_ms, t.segmentation.outliers_ms,
        t.segmentation.normals_ms, t.segmentation.plane_ms, t.segmentation.classify_ms, t.mask_ms,
        t.total_ms);
    ctx_->log(LogLevel::kDebug, line);
    if (ctx_->profiling()) {
      // --profile: the same stage times (thread CPU ms), per segmented keyframe.
      const std::pair<const char*, double> stages[] = {
          {"backproject", t.backproject_ms},        {"accumulate", t.accumulate_ms},
          {"voxel", t.segmentation.voxel_ms},       {"outliers", t.segmentation.outliers_ms},
          {"normals", t.segmentation.normals_ms},   {"ransac", t.segmentation.plane_ms},
          {"classify", t.segmentation.classify_ms}, {"mask", t.mask_ms},
          {"segmentation_total", t.total_ms}};
      for (const auto& [name, ms] : stages) ctx_->record_stage(name, ms);
    }
  }

  NodeContext* ctx_ = nullptr;
  static void fill_plane(GroundEstimate* g, const GroundPlane& plane, const CameraAttitude& a) {
    g->plane = plane, g->pitch_rad = a.pitch_rad, g->roll_rad = a.roll_rad;
    g->horizon_row = a.horizon_row ? *a.horizon_row : std::numeric_limits<double>::quiet_NaN();
  }
  void emit_ground(Outputs& out, const trailscope::Keyframe& kf, bool valid,
                   const std::string& reason, const GroundPlane& plane, const CameraAttitude& a,
                   int inliers) {
    auto g = std::make_shared<GroundEstimate>();
    g->seq = kf.seq, g->t_ns = kf.t_ns, g->keyframe_id = kf.id, g->valid = valid,
    g->reason = reason, g->inliers = inliers;
    if (valid) fill_plane(g.get(), plane, a);
    out.emit(kGround, g);
  }
  static void emit_mask(Outputs& out, int64_t seq, int64_t t_ns, int64_t data_seq,
                        int64_t data_t_ns, const ground_ransac::ObstacleMask& m, bool reprojected,
                        cv::Size frame_size) {
    auto p = std::make_shared<trailscope::ObstacleMask>();
    p->seq = seq, p->t_ns = t_ns, p->data_seq = data_seq, p->data_t_ns = data_t_ns,
    p->reprojected = reprojected;
    p->full = m.binary, p->graded = m.graded, p->detector = m.detector * 255;
    if (!p->full.empty() &&
        p->full.size() != frame_size) {  // keyframes at the depth source's work size
      cv::resize(m.binary, p->full, frame_size, 0, 0, cv::INTER_NEAREST);
      cv::resize(m.graded, p->graded, frame_size, 0, 0, cv::INTER_NEAREST);
    }
    out.emit(kObstacles, p);
  }

  std::unique_ptr<GroundRansac> core_;
  std::unique_ptr<RevisionSchedule> schedule_;
  bool reproject_ = true;
  bool warned_unusable_ = false;
};

}  // namespace
}  // namespace trailscope::ground_ransac

TRAILSCOPE_PLUGIN("ground_ransac", "0.1.0",
                  TRAILSCOPE_NODE_CLASS(trailscope::ground_ransac::GroundRansacNode))
