// depth_lsd node: semi-dense direct monocular SLAM (the paper's 3-D source) on the LsdSlam core. A
// pose per frame; a Keyframe packet (semi_dense) for every new keyframe revision, `final` once it
// stops changing. With --realtime, mapping runs on a thread of the core's own (LsdSlam::
// StartMappingThread): process() only tracks, and keyframes go out through emit_async.
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <map>
#include <memory>
#include <mutex>
#include <opencv2/imgproc.hpp>

#include "trailscope/depth_lsd/lsd_slam.h"

namespace trailscope::depth_lsd {
namespace {

using O = LsdOptions;

const OptionBinder<O>& binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    // The paper's tuned values (LSD-SLAM's own defaults in brackets).
    b.real(
        "min_use_grad", [](O& o) -> double& { return o.stereo.min_use_grad; }, 0, 255,
        "gradient a pixel needs to get depth (paper 10, LSD 5)");
    b.real(
        "camera_pixel_noise", [](O& o) -> double& { return o.stereo.camera_pixel_noise; }, 0.01,
        255, "image intensity noise sigma_I (paper 5, LSD 4)");
    b.real(
        "kf_usage_weight", [](O& o) -> double& { return o.keyframe.kf_usage_weight; }, 0, 1000,
        "keyframe score weight of usage (paper 6, LSD 4)");
    b.real(
        "kf_dist_weight", [](O& o) -> double& { return o.keyframe.kf_dist_weight; }, 0, 1000,
        "keyframe score weight of distance (paper 16, LSD 3)");
    b.real(
        "depth_smoothing_factor",
        [](O& o) -> double& { return o.regularization.depth_smoothing_factor; }, 0, 1000,
        "regularisation strength (paper 5, LSD 1)");
    b.choice(
        "initialization", [](O& o) -> Initialization& { return o.initialization; },
        std::vector<std::pair<std::string, Initialization>>{{"random", Initialization::kRandom},
                                                            {"two_view", Initialization::kTwoView}},
        "random inverse depth on the first frame (LSD-SLAM) or a two-view essential-matrix start");
    b.flag(
        "use_motion_model", [](O& o) -> bool& { return o.use_motion_model; },
        "constant-velocity initial guess for tracking");
    // Tracking (algorithms.md).
    b.integer(
        "coarsest_level", [](O& o) -> int& { return o.tracker.coarsest_level; }, 0,
        kPyramidLevels - 1, "coarsest pyramid level of alignment (4)");
    b.integer(
        "finest_level", [](O& o) -> int& { return o.tracker.finest_level; }, 0, kPyramidLevels - 1,
        "finest pyramid level of alignment (1)");
    b.real(
        "huber", [](O& o) -> double& { return o.tracker.huber_threshold; }, 0, 100,
        "Huber threshold on normalised residuals (1.5)");
    b.real(
        "lambda_success_factor", [](O& o) -> double& { return o.tracker.lambda_success_factor; }, 0,
        1, "LM lambda factor after a success (0.5)");
    b.real(
        "lambda_failure_factor", [](O& o) -> double& { return o.tracker.lambda_failure_factor; }, 1,
        1000, "LM lambda factor after a failure (2)");
    b.real(
        "min_good_ratio", [](O& o) -> double& { return o.tracker.min_good_ratio; }, 0, 1,
        "tracking is good when good/(good+bad) exceeds this (0.5)");
    b.real(
        "min_good_per_pixel", [](O& o) -> double& { return o.tracker.min_good_per_pixel; }, 0, 1,
        "and good residuals / finest-level pixels exceeds this");
    b.integer(
        "max_consecutive_failures", [](O& o) -> int& { return o.tracker.max_consecutive_failures; },
        1, 1000, "end an LM level after this many rejected steps in a row");
    // Stereo and the inverse-depth filter.
    b.real(
        "search_sigmas", [](O& o) -> double& { return o.stereo.search_sigmas; }, 0, 100,
        "epipolar search over idepth +- k sigma (2)");
    b.real(
        "max_ssd", [](O& o) -> double& { return o.stereo.max_ssd; }, 0, 1e7,
        "reject a match with SSD above max_ssd + ssd_grad_factor*sqrt(grad) (1300)");
    b.real(
        "ssd_grad_factor", [](O& o) -> double& { return o.stereo.ssd_grad_factor; }, 0, 1e4,
        "SSD limit growth with the gradient along the line (20)");
    b.real(
        "min_best_ratio", [](O& o) -> double& { return o.stereo.min_best_ratio; }, 1, 100,
        "best SSD must be this much better than the second (1.5)");
    b.real(
        "succ_var_inflation", [](O& o) -> double& { return o.filter.succ_var_inflation; }, 1, 10,
        "prediction inflates the variance by this (1.01)");
    b.real(
        "fail_var_inflation", [](O& o) -> double& { return o.filter.fail_var_inflation; }, 1, 10,
        "an inconsistent observation inflates it by this (1.1)");
    b.real(
        "max_var", [](O& o) -> double& { return o.filter.max_var; }, 0, 100,
        "drop a hypothesis whose variance exceeds this (0.25)");
    b.integer(
        "validity_increment", [](O& o) -> int& { return o.filter.validity_increment; }, 0, 1000,
        "validity counter + on success (5)");
    b.integer(
        "validity_decrement", [](O& o) -> int& { return o.filter.validity_decrement; }, 0, 1000,
        "validity counter - on failure (5)");
    b.integer(
        "regularization_radius", [](O& o) -> int& { return o.regularization.radius; }, 0, 10,
        "regularisation window half-size (2: 5x5)");
    // Keyframes and the map.
    b.real(
        "kf_threshold_base", [](O& o) -> double& { return o.keyframe.threshold_base; }, 0, 10,
        "keyframe threshold min(base + (1-base)*N/5, 1) (0.2)");
    b.real(
        "kf_initial_factor",
        [](O& o) -> double& { return o.keyframe.initialization_threshold_factor; }, 0, 10,
        "x this while fewer than 5 keyframes (0.7)");
    b.flag(
        "pose_graph", [](O& o) -> bool& { return o.graph.enabled; },
        "optimise the keyframe graph with Sim(3) constraints (Ceres)");
    b.integer(
        "graph_neighbours", [](O& o) -> int& { return o.graph.neighbours; }, 0, 100,
        "Sim(3) constraints from a finished keyframe to this many earlier ones");
    b.integer(
        "final_after_keyframes", [](O& o) -> int& { return o.graph.final_after_keyframes; }, 1,
        1000, "a keyframe can become final this many keyframes after it");
    b.integer(
        "relocalization_candidates",
        [](O& o) -> int& { return o.relocalization.max_candidates_per_frame; }, 0, 100,
        "keyframes tried per lost frame");
    b.integer(
        "two_view_max_wait", [](O& o) -> int& { return o.two_view.max_wait_frames; }, 1, 100000,
        "two_view: after this many frames without a start, start the wait again from the newest "
        "frame");
    b.real(
        "two_view_ambiguity_margin", [](O& o) -> double& { return o.two_view.ambiguity_margin; }, 0,
        0.999,
        "two_view: wait while a different motion's stereo match ratio is within this of the best "
        "(0.005)");
    b.integer(
        "candidate_grad_radius", [](O& o) -> int& { return o.stereo.candidate_grad_radius; }, 0, 3,
        "stereo candidates: gradient test on the max over a (2r+1)^2 window (1, LSD's 3x3; 0 = own "
        "gradient)");
    b.flag(
        "fill_holes_every_update",
        [](O& o) -> bool& { return o.regularization.fill_holes_every_update; },
        "fill holes after every depth update as LSD-SLAM does (true; false = only on a new "
        "keyframe)");
    b.real(
        "hole_fill_min_grad", [](O& o) -> double& { return o.regularization.hole_fill_min_grad; },
        0, 255, "fill holes only on pixels whose 3x3 max gradient reaches this (5, LSD-SLAM)");
    b.integer(
        "hole_fill_min_validity_sum",
        [](O& o) -> int& { return o.regularization.hole_fill_min_validity_sum; }, 0, 100000,
        "a hole is filled when the validity counters in its 5x5 window sum to more than this (30, "
        "LSD-SLAM)");
    b.integer(
        "propagation_min_validity",
        [](O& o) -> int& { return o.keyframe.propagation_min_validity; }, 0, 1000,
        "propagate only hypotheses with at least this validity (1: not never-confirmed fills; 0 = "
        "all, LSD-SLAM)");
    b.real(
        "propagation_min_grad", [](O& o) -> double& { return o.keyframe.propagation_min_grad; }, 0,
        255,
        "drop propagated depths on new-keyframe pixels with a gradient below this (5; 0 keeps "
        "all)");
    return b;
  }();
  return b;
}

trailscope::Sim3 to_packet(const depth_lsd::Sim3& s) {
  return trailscope::Sim3(s.quaternion(), s.translation(), s.scale());
}

class DepthLsdNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr OutputPort<CameraPose> kPoses{"poses"};
  static constexpr OutputPort<trailscope::Keyframe> kKeyframes{"keyframes"};
  ~DepthLsdNode() override {
    if (slam_) slam_->StopMappingThread();  // before the members the callback uses go
  }

  static NodeContract contract() {
    NodeContract c;
    c.name = "depth_lsd";
    c.doc = "semi-dense direct monocular SLAM in the manner of LSD-SLAM (the paper's 3-D source)";
    c.input(kFrames, "every frame; tracking needs them all", SyncPolicy::kTrigger);
    c.output(kPoses, "a pose and tracking state for every frame");
    c.output(kKeyframes,
             "semi-dense keyframes: a packet per revision, final when it stops changing");
    c.param_int("width", 0, 0, 8192,
                "resize frames to this width first (0 = the frames' width; any size works: the "
                "core crops to the centred multiple-of-16 window)");
    c.param_int("height", 0, 0, 8192,
                "resize frames to this height first (0 = the frames' height)");
    binder().declare(&c);
    return c;
  }

  Status configure(const Params& p, NodeContext& ctx) override {
    options_ = binder().apply(p);
    std::string err;
    if (!binder().IsValid(options_, p, &err)) return Status::Error(err);
    width_ = static_cast<int>(p.get_int("width")), height_ = static_cast<int>(p.get_int("height"));
    if ((width_ > 0 && width_ < 16) || (height_ > 0 && height_ < 16))
      return Status::Error("width and height must be 0 (the frames' size) or at least 16");
    seed_ = ctx.seed();
    ctx_ = &ctx;
    threaded_ = ctx.realtime();
    if (!ctx.camera())
      return Status::Error(
          "depth_lsd needs a camera: pass --camera, set camera: in the graph, or put camera.yaml "
          "in the input folder");
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    if (!frame->camera)
      return Status::Error("frame " + std::to_string(frame->seq) + " carries no camera");
    if (!slam_) {
      const int w = width_ ? width_ : frame->grey.cols, h = height_ ? height_ : frame->grey.rows;
      if (w < 16 || h < 16)
        return Status::Error("frame " + std::to_string(frame->seq) + " is " + std::to_string(w) +
                             "x" + std::to_string(h) + "; depth_lsd needs at least 16x16");
      camera_ = std::make_shared<CameraModel>(frame->camera->scaled(w, h));
      slam_ = std::make_unique<LsdSlam>(options_, camera_->pinhole(), seed_);
      if (threaded_)
        slam_->StartMappingThread([this](MapUpdate u) {
          RecordStages(u.timings);
          for (const KeyframeSnapshot& s : u.changed)
            ctx_->emit_async(kKeyframes, ToPacket(s, TakeColour(s)));
        });
    }
    cv::Mat grey = frame->grey;
    if (grey.cols != camera_->width || grey.rows != camera_->height)
      cv::resize(frame->grey, grey, cv::Size(camera_->width, camera_->height), 0, 0,
                 cv::INTER_AREA);
    const int seq = static_cast<int>(frame->seq);
    const TrackResult r =
        threaded_ ? slam_->Track(grey, frame->t_ns, seq) : slam_->Process(grey, frame->t_ns, seq);
    auto pose = std::make_shared<CameraPose>();
    pose->seq = frame->seq, pose->t_ns = frame->t_ns;
    pose->tracking = r.state;
    if (r.state == TrackingState::kOk && !r.pose_valid)
      pose->tracking = trailscope::TrackingState::kLost;
    pose->reason = r.reason;
    if (r.pose_valid) pose->T_world_cam = to_packet(r.T_world_cam);
    pose->keyframe = r.is_new_keyframe;
    out.emit(kPoses, pose);
    RecordStages(r.timings);
    // Threaded, the frame's keyframe (if it asked for one) is made later: its colour waits here.
    if (threaded_ && r.is_new_keyframe && r.changed_keyframes.empty()) {
      std::lock_guard<std::mutex> lock(colour_mutex_);
      colour_[frame->seq] = frame->bgr;
    }
    for (int id : r.changed_keyframes) {
      const KeyframeSnapshot s = slam_->Snapshot(id);
      cv::Mat bgr;
      if (s.seq == frame->seq) bgr = frame->bgr;
      out.emit(kKeyframes, ToPacket(s, bgr));
    }
    return Status::Ok();
  }

  Status finish(Outputs&) override {
    if (!slam_ || !threaded_) return Status::Ok();
    slam_->StopMappingThread();  // what it still maps goes out through emit_async
    const MappingCounts c = slam_->mapping_counts();
    ctx_->log(LogLevel::kInfo, "mapping thread: " + std::to_string(c.jobs) + " tracked frames, " +
                                   std::to_string(c.depth_updates) + " depth updates, " +
                                   std::to_string(c.keyframes) + " keyframes, " +
                                   std::to_string(c.skipped_behind) +
                                   " skipped behind newer frames, " + std::to_string(c.stale) +
                                   " tracked on a keyframe already replaced");
    return Status::Ok();
  }

 private:
  std::shared_ptr<trailscope::Keyframe> ToPacket(const KeyframeSnapshot& s,
                                                 const cv::Mat& bgr) const {
    auto kf = std::make_shared<trailscope::Keyframe>();
    kf->seq = s.seq, kf->t_ns = s.t_ns, kf->id = s.id, kf->revision = s.revision,
    kf->final = s.is_final;
    kf->T_world_cam = to_packet(s.T_world_cam);  // maps the keyframe's idepth units to the world
    kf->density = trailscope::DepthDensity::kSemiDense;
    kf->grey = s.grey, kf->idepth = s.idepth, kf->idepth_var = s.variance, kf->camera = camera_;
    if (bgr.size() == s.grey.size()) kf->bgr = bgr;
    return kf;
  }

  // The colour image of a new keyframe's frame, kept since its process() call (mapping thread).
  cv::Mat TakeColour(const KeyframeSnapshot& s) {
    if (s.revision != 0) return cv::Mat();
    std::lock_guard<std::mutex> lock(colour_mutex_);
    auto it = colour_.find(s.seq);
    if (it == colour_.end()) return cv::Mat();
    cv::Mat bgr = it->second;
    colour_.erase(colour_.begin(), std::next(it));  // older requests were carried out before
    return bgr;
  }

  // --profile: the core's stage times (wall ms, steady clock). Inline a call holds both halves;
  // threaded, tracking's come from process() and mapping's from the mapping thread.
  void RecordStages(const StageTimings& t) {
    if (!ctx_->profiling()) return;
    const std::pair<const char*, double> stages[] = {{"pyramid", t.pyramid_ms},
                                                     {"tracking", t.tracking_ms},
                                                     {"relocalization", t.relocalization_ms},
                                                     {"depth_update", t.depth_update_ms},
                                                     {"keyframe", t.keyframe_ms},
                                                     {"graph", t.graph_ms}};
    for (const auto& [name, ms] : stages)
      if (ms > 0) ctx_->record_stage(name, ms);
  }

  NodeContext* ctx_ = nullptr;
  bool threaded_ = false;
  std::mutex colour_mutex_;
  std::map<int64_t, cv::Mat> colour_;
  LsdOptions options_;
  uint64_t seed_ = 0;
  int width_ = 0, height_ = 0;
  std::shared_ptr<CameraModel> camera_;
  std::unique_ptr<LsdSlam> slam_;
};

}  // namespace
}  // namespace trailscope::depth_lsd

TRAILSCOPE_PLUGIN("depth_lsd", "0.1.0", TRAILSCOPE_NODE_CLASS(trailscope::depth_lsd::DepthLsdNode))
