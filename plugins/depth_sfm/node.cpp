// depth_sfm node: the sparse SfM depth source (OpenGV minimal solvers + Ceres local BA) with the
// same ports and packets as depth_lsd, so a graph swaps `plugin: depth_lsd` for `plugin: depth_sfm`
// and nothing else changes. Keyframes are `sparse`: inverse depth at the feature pixels, NaN
// elsewhere. With --realtime the core's bundle adjustment runs on a mapping thread of its own
// (SparseSfm::StartMappingThread): process() tracks, and a keyframe's revisions go out in the
// first call after the thread is done with it (their own seq, as later revisions always do).
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "trailscope/depth_sfm/sparse_sfm.h"

namespace trailscope::depth_sfm {
namespace {

using O = SfmOptions;

const OptionBinder<O>& Binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    b.integer(
        "max_features", [](O& o) -> int& { return o.features.max_features; }, 10, 100000,
        "live KLT tracks to keep (bucketed over the image)");
    b.integer(
        "grid_cols", [](O& o) -> int& { return o.features.grid_cols; }, 1, 100,
        "bucketing grid columns");
    b.integer(
        "grid_rows", [](O& o) -> int& { return o.features.grid_rows; }, 1, 100,
        "bucketing grid rows");
    b.integer(
        "fast_threshold", [](O& o) -> int& { return o.features.fast_threshold; }, 1, 255,
        "FAST threshold (20)");
    b.integer(
        "fast_min_threshold", [](O& o) -> int& { return o.features.fast_min_threshold; }, 1, 255,
        "FAST retry threshold in empty cells (7)");
    b.integer(
        "klt_window_px", [](O& o) -> int& { return o.features.klt_window_px; }, 3, 101,
        "KLT window side");
    b.integer(
        "klt_pyramid_levels", [](O& o) -> int& { return o.features.klt_pyramid_levels; }, 0, 8,
        "KLT pyramid levels");
    b.flag(
        "forward_backward_check", [](O& o) -> bool& { return o.features.forward_backward_check; },
        "track back and drop tracks that do not return");
    b.choice(
        "relative_pose", [](O& o) -> RelativePoseAlgorithm& { return o.init.algorithm; },
        std::vector<std::pair<std::string, RelativePoseAlgorithm>>{
            {"nister", RelativePoseAlgorithm::kNister},
            {"stewenius", RelativePoseAlgorithm::kStewenius}},
        "OpenGV 5-point solver for the two-view initialisation");
    b.real(
        "init_min_parallax_deg", [](O& o) -> double& { return o.init.min_median_parallax_deg; }, 0,
        90, "initialisation needs this median ray angle");
    b.real(
        "init_ransac_threshold_px", [](O& o) -> double& { return o.init.ransac_threshold_px; },
        0.01, 100, "5-point RANSAC inlier threshold");
    b.real(
        "max_reprojection_error_px",
        [](O& o) -> double& { return o.triangulation.max_reprojection_error_px; }, 0.01, 100,
        "triangulation: reprojection check");
    b.real(
        "min_parallax_deg", [](O& o) -> double& { return o.triangulation.min_parallax_deg; }, 0, 90,
        "triangulation: minimum ray angle");
    b.choice(
        "absolute_pose", [](O& o) -> AbsolutePoseAlgorithm& { return o.tracking.algorithm; },
        std::vector<std::pair<std::string, AbsolutePoseAlgorithm>>{
            {"kneip", AbsolutePoseAlgorithm::kKneip}, {"epnp", AbsolutePoseAlgorithm::kEpnp}},
        "OpenGV absolute pose solver in RANSAC for tracking");
    b.real(
        "pnp_ransac_threshold_px", [](O& o) -> double& { return o.tracking.ransac_threshold_px; },
        0.01, 100, "absolute-pose RANSAC inlier threshold");
    b.integer(
        "min_inliers", [](O& o) -> int& { return o.tracking.min_inliers; }, 3, 100000,
        "fewer pose inliers: the frame is lost");
    b.real(
        "keyframe_parallax_deg", [](O& o) -> double& { return o.keyframes.min_parallax_deg; }, 0,
        90, "a keyframe when the parallax since the last one exceeds this");
    b.real(
        "keyframe_tracked_ratio", [](O& o) -> double& { return o.keyframes.min_tracked_ratio; }, 0,
        1, "or when tracked map points fall below this share");
    b.integer(
        "keyframe_max_frames", [](O& o) -> int& { return o.keyframes.max_frames_between; }, 0,
        100000, "always a keyframe after this many frames (0 = off)");
    b.integer(
        "ba_window", [](O& o) -> int& { return o.bundle.window_keyframes; }, 2, 1000,
        "keyframes in the local bundle adjustment");
    b.real(
        "ba_huber_px", [](O& o) -> double& { return o.bundle.huber_delta_px; }, 0.01, 100,
        "BA robust loss (Huber) scale");
    b.integer(
        "ba_iterations", [](O& o) -> int& { return o.bundle.max_iterations; }, 1, 1000,
        "Levenberg-Marquardt iterations per keyframe");
    b.integer(
        "reinit_after_lost_frames", [](O& o) -> int& { return o.map.reinit_after_lost_frames; }, 1,
        100000, "lost this many frames in a row: start a new map");
    return b;
  }();
  return b;
}

class DepthSfmNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr OutputPort<CameraPose> kPoses{"poses"};
  static constexpr OutputPort<trailscope::Keyframe> kKeyframes{"keyframes"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "depth_sfm";
    c.doc =
        "sparse SfM: FAST+KLT, OpenGV 5-point init and P3P tracking, Ceres local bundle adjustment";
    c.input(kFrames, "every frame; tracking needs them all", SyncPolicy::kTrigger);
    c.output(kPoses, "a pose and tracking state for every frame");
    c.output(kKeyframes,
             "sparse keyframes: a packet per revision, final when out of the BA window");
    Binder().declare(&c);
    return c;
  }

  trailscope::Status configure(const Params& p, NodeContext& ctx) override {
    options_ = Binder().apply(p);
    std::string err;
    if (!Binder().IsValid(options_, p, &err)) return trailscope::Status::Error(err);
    if (!ctx.camera())
      return trailscope::Status::Error(
          "depth_sfm needs a camera: pass --camera, set camera: in the graph, or put camera.yaml "
          "in the input folder");
    seed_ = ctx.seed();
    ctx_ = &ctx;
    threaded_ = ctx.realtime();
    return trailscope::Status::Ok();
  }

  trailscope::Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    if (!frame->camera)
      return trailscope::Status::Error("frame " + std::to_string(frame->seq) +
                                       " carries no camera");
    if (!sfm_) {
      camera_ = frame->camera;
      sfm_ = std::make_unique<SparseSfm>(options_, camera_->pinhole(), seed_);
      if (threaded_) sfm_->StartMappingThread();
    }
    const FrameResult r = sfm_->Process(frame->grey, frame->t_ns, static_cast<int>(frame->seq));
    auto pose = std::make_shared<CameraPose>();
    pose->seq = frame->seq, pose->t_ns = frame->t_ns, pose->tracking = r.state,
    pose->reason = r.reason;
    if (r.pose_valid) pose->T_world_cam = r.T_world_cam;
    pose->keyframe = r.is_new_keyframe;
    out.emit(kPoses, pose);
    // Threaded, a keyframe's first revision comes out in a later call: its colour waits here.
    if (threaded_ && r.is_new_keyframe) colour_[frame->seq] = frame->bgr;
    for (const auto& s : r.keyframes) emit(out, s, frame.get());
    RecordStages(r.timings);
    return trailscope::Status::Ok();
  }

  trailscope::Status finish(Outputs& out) override {
    if (!sfm_) return trailscope::Status::Ok();
    for (const auto& s : sfm_->Finish()) emit(out, s, nullptr);
    if (threaded_) {
      const MappingCounts c = sfm_->mapping_counts();
      ctx_->log(LogLevel::kInfo, "mapping thread: " + std::to_string(c.jobs) +
                                     " bundle adjustments, " + std::to_string(c.deferred) +
                                     " frames waited to make a keyframe, " +
                                     std::to_string(c.culled_tracks) + " tracks culled");
    }
    return trailscope::Status::Ok();
  }

 private:
  void emit(Outputs& out, const KeyframeSnapshot& s, const Frame* frame) {
    auto kf = std::make_shared<trailscope::Keyframe>();
    kf->seq = s.seq, kf->t_ns = s.t_ns, kf->id = s.id, kf->revision = s.revision,
    kf->final = s.final;
    kf->T_world_cam = s.T_world_cam;
    kf->density = s.density;
    kf->grey = s.grey, kf->idepth = s.inverse_depth, kf->idepth_var = s.variance,
    kf->camera = camera_;
    if (frame && frame->seq == s.seq) kf->bgr = frame->bgr;
    if (threaded_ && s.revision == 0) {
      auto it = colour_.find(s.seq);
      if (it != colour_.end()) {
        kf->bgr = it->second;
        colour_.erase(colour_.begin(), std::next(it));  // older keyframes went out before
      }
    }
    out.emit(kKeyframes, kf);
  }

  // --profile: the core's stage times (wall ms), each stage counted in the calls that ran it.
  void RecordStages(const StageTimings& t) {
    if (!ctx_->profiling()) return;
    const std::pair<const char*, double> stages[] = {
        {"pyramid", t.pyramid_ms},  {"tracking", t.tracking_ms}, {"pose", t.pose_ms},
        {"init", t.init_ms},        {"mapping", t.mapping_ms},   {"ba", t.ba_ms},
        {"snapshot", t.snapshot_ms}};
    for (const auto& [name, ms] : stages)
      if (ms > 0) ctx_->record_stage(name, ms);
  }

  NodeContext* ctx_ = nullptr;
  SfmOptions options_;
  uint64_t seed_ = 0;
  bool threaded_ = false;              // --realtime: the core's mapping thread
  std::map<int64_t, cv::Mat> colour_;  // threaded: keyframe frames' colour, by seq
  std::shared_ptr<const CameraModel> camera_;
  std::unique_ptr<SparseSfm> sfm_;
};

}  // namespace
}  // namespace trailscope::depth_sfm

TRAILSCOPE_PLUGIN("depth_sfm", "0.1.0", TRAILSCOPE_NODE_CLASS(trailscope::depth_sfm::DepthSfmNode))
