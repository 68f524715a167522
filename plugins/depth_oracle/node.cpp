// depth_oracle node: ground-truth depth and poses of a trailsim (or other ground-truth) sequence,
// emitted as the CameraPose and Keyframe packets a depth source emits. The ablation's upper bound —
// it reads the ground truth, so it refuses to run without the ground-truth folder and says so.
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>
#include <trailscope/trailsim/sequence_reader.h>

#include <memory>

#include "trailscope/depth_oracle/depth_oracle.h"

namespace trailscope::depth_oracle {
namespace {

using O = OracleOptions;

const OptionBinder<O>& binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    b.integer(
        "keyframe_every", [](O& o) -> int& { return o.keyframe_every_n; }, 1, 100000,
        "a keyframe every N frames");
    b.choice(
        "density", [](O& o) -> DepthDensity& { return o.density; },
        std::vector<std::pair<std::string, DepthDensity>>{{"dense", DepthDensity::kDense},
                                                          {"semi_dense", DepthDensity::kSemiDense},
                                                          {"sparse", DepthDensity::kSparse}},
        "keep every pixel, only high-gradient pixels (mimics LSD-SLAM) or only corners (mimics "
        "SfM)");
    b.real(
        "min_gradient", [](O& o) -> double& { return o.min_gradient; }, 0, 1000,
        "semi_dense: grey gradient threshold (minUseGrad)");
    b.integer(
        "max_corners", [](O& o) -> int& { return o.max_corners; }, 1, 100000,
        "sparse: at most this many corners");
    b.real(
        "corner_quality", [](O& o) -> double& { return o.corner_quality; }, 0, 1,
        "sparse: Shi-Tomasi quality level");
    b.real(
        "corner_min_distance_px", [](O& o) -> double& { return o.corner_min_distance_px; }, 0, 1000,
        "sparse: corner spacing");
    b.real(
        "noise_sigma", [](O& o) -> double& { return o.idepth_noise_sigma; }, 0, 100,
        "Gaussian noise on inverse depth, 1/m (0 = exact)");
    b.real(
        "base_variance", [](O& o) -> double& { return o.base_variance; }, 0, 100,
        "reported idepth variance on top of noise_sigma^2");
    b.real(
        "scale", [](O& o) -> double& { return o.scale; }, 0, 1e6,
        "map scale factor (monocular mimic); 0 = drawn from the seed");
    b.real(
        "random_scale_min", [](O& o) -> double& { return o.random_scale_min; }, 1e-6, 1e6,
        "scale 0: lower end of the log-uniform draw");
    b.real(
        "random_scale_max", [](O& o) -> double& { return o.random_scale_max; }, 1e-6, 1e6,
        "scale 0: upper end");
    b.flag(
        "origin_at_first_frame", [](O& o) -> bool& { return o.origin_at_first_frame; },
        "world frame = the first camera (as monocular SLAM)");
    b.real(
        "min_depth_m", [](O& o) -> double& { return o.min_depth_m; }, 0, 1e6,
        "nearer depths are 'no estimate'");
    b.real(
        "max_depth_m", [](O& o) -> double& { return o.max_depth_m; }, 0, 1e6,
        "farther depths are 'no estimate'");
    return b;
  }();
  return b;
}

Sim3 to_sim3(const Eigen::Isometry3d& T) {
  return Sim3(Eigen::Quaterniond(T.linear()), T.translation(), 1.0);
}

class DepthOracleNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr InputPort<CameraPose> kGtPoses{"gt_poses"};
  static constexpr InputPort<DepthImage> kGtDepth{"gt_depth"};
  static constexpr OutputPort<CameraPose> kPoses{"poses"};
  static constexpr OutputPort<Keyframe> kKeyframes{"keyframes"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "depth_oracle";
    c.doc =
        "ground-truth poses and depth as a depth source (needs the ground-truth folder; not "
        "monocular)";
    c.input(kFrames, "frames of the ground-truth sequence", SyncPolicy::kTrigger);
    c.input(kGtPoses, "with from_ports: the true pose of each frame (a gt_* port)",
            SyncPolicy::kExact, false);
    c.input(kGtDepth, "with from_ports: the true depth of each frame (a gt_* port)",
            SyncPolicy::kExact, false);
    c.output(kPoses, "the true pose of every frame (scaled when scale != 1)");
    c.output(kKeyframes, "true inverse depth every keyframe_every frames, degraded as configured");
    c.param_path("ground_truth", "", "folder with depth/ and groundtruth.txt (default: --input)");
    c.param_bool("from_ports", false,
                 "take the ground truth from gt_poses and gt_depth (a closed-loop source) instead "
                 "of a folder");
    binder().declare(&c);
    return c;
  }

  Status configure(const Params& p, NodeContext& ctx) override {
    from_ports_ = p.get_bool("from_ports");
    if (from_ports_) return make_oracle(p, ctx);
    std::string dir = p.get_string("ground_truth");
    if (dir.empty()) dir = ctx.variable("input");
    if (dir.empty())
      return Status::Error(
          "depth_oracle reads ground truth and needs its folder: pass --input of a sequence with "
          "depth/ and groundtruth.txt, or set 'ground_truth'");
    try {
      reader_ = std::make_unique<trailsim::SequenceReader>(dir);
    } catch (const std::exception& e) {
      return Status::Error(std::string("depth_oracle: ") + e.what());
    }
    if (!reader_->has_depth() || !reader_->has_poses())
      return Status::Error("depth_oracle: '" + dir +
                           "' has no ground truth (depth/ and groundtruth.txt); it cannot "
                           "stand in for a monocular depth source on a sequence without it");
    return make_oracle(p, ctx);
  }

  Status make_oracle(const Params& p, NodeContext& ctx) {
    const O o = binder().apply(p);
    std::string err;
    if (!binder().IsValid(o, p, &err)) return Status::Error(err);
    oracle_ = std::make_unique<DepthOracle>(o, ctx.seed());
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    OracleInput oi;
    oi.seq = frame->seq, oi.t_ns = frame->t_ns, oi.bgr = frame->bgr;
    if (from_ports_) {
      auto pose = in.get(kGtPoses);
      auto depth = in.get(kGtDepth);
      if (!pose || !depth)
        return Status::Error("frame " + std::to_string(frame->seq) +
                             ": from_ports needs gt_poses and gt_depth connected and present for "
                             "every frame");
      oi.depth_m = depth->depth_m;
      oi.T_world_cam = Eigen::Isometry3d::Identity();
      oi.T_world_cam.linear() = pose->T_world_cam.rotation();
      oi.T_world_cam.translation() = pose->T_world_cam.t;
    } else {
      if (frame->seq < 0 || frame->seq >= reader_->size())
        return Status::Error("frame " + std::to_string(frame->seq) +
                             " is beyond the ground truth's " + std::to_string(reader_->size()) +
                             " frames");
      oi.depth_m = reader_->load_depth_m(static_cast<int>(frame->seq));
      oi.T_world_cam = reader_->pose(static_cast<int>(frame->seq));
    }
    if (oi.depth_m.size() != frame->bgr.size())
      return Status::Error("ground-truth depth is " + std::to_string(oi.depth_m.cols) + "x" +
                           std::to_string(oi.depth_m.rows) + " but frames are " +
                           std::to_string(frame->bgr.cols) + "x" + std::to_string(frame->bgr.rows) +
                           " (do not resize the source when using depth_oracle)");
    const OracleResult r = oracle_->process(oi);
    auto pose = std::make_shared<CameraPose>();
    pose->seq = frame->seq, pose->t_ns = frame->t_ns;
    pose->tracking = r.ok ? TrackingState::kOk : TrackingState::kLost;
    pose->reason = r.ok ? "" : r.reason;
    pose->T_world_cam = to_sim3(r.T_world_cam);
    pose->keyframe = r.is_keyframe;
    out.emit(kPoses, pose);
    if (r.is_keyframe) {
      auto kf = std::make_shared<Keyframe>();
      kf->seq = frame->seq, kf->t_ns = frame->t_ns, kf->id = r.keyframe.id, kf->revision = 0,
      kf->final = true;
      kf->T_world_cam = to_sim3(r.keyframe.T_world_cam);
      kf->density = r.keyframe.density;
      kf->bgr = frame->bgr, kf->grey = frame->grey, kf->camera = frame->camera;
      kf->idepth = r.keyframe.idepth, kf->idepth_var = r.keyframe.variance;
      out.emit(kKeyframes, kf);
    }
    return Status::Ok();
  }

 private:
  bool from_ports_ = false;
  std::unique_ptr<trailsim::SequenceReader> reader_;
  std::unique_ptr<DepthOracle> oracle_;
};

}  // namespace
}  // namespace trailscope::depth_oracle

TRAILSCOPE_PLUGIN("depth_oracle", "0.1.0",
                  TRAILSCOPE_NODE_CLASS(trailscope::depth_oracle::DepthOracleNode))
