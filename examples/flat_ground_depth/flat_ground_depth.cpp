// A minimal depth source as a plugin (README, "Writing a depth source"): the flat-ground model of
// flat_ground_model.h, wrapped in a node with the ports and packets of the depth-source role. It
// fills in for depth_lsd in configs/paper.yaml by changing the depth node's plugin: line and its
// params: block only:
//   plugin: flat_ground_depth
//   params: { camera_height_m: 2.5, pitch_deg: 24 }
// It reads no ground truth: height and pitch are what the user knows of the camera's mount.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <string>

#include "flat_ground_model.h"

namespace flat_ground_depth {

class FlatGroundDepth : public trailscope::Node {
 public:
  // The depth-source role's ports: the same names as depth_lsd's, so that a graph's connections
  // (ground/keyframes, ground/poses, out/poses ...) stay as they are.
  static constexpr trailscope::InputPort<trailscope::Frame> kFrames{"frames"};
  static constexpr trailscope::OutputPort<trailscope::CameraPose> kPoses{"poses"};
  static constexpr trailscope::OutputPort<trailscope::Keyframe> kKeyframes{"keyframes"};

  static trailscope::NodeContract contract() {
    const FlatGroundModel defaults;  // the defaults are stated once, in the model
    trailscope::NodeContract c;
    c.name = "flat_ground_depth";
    c.doc =
        "example depth source: the depth of a flat, level ground seen from a known height and "
        "pitch";
    c.input(kFrames, "every frame (its camera sizes the depth image)",
            trailscope::SyncPolicy::kTrigger);
    c.output(kPoses, "one pose a frame: tracking lost, since the model does not track");
    c.output(kKeyframes, "every keyframe_every-th frame: the flat ground's inverse depth");
    c.param_double("camera_height_m", defaults.camera_height_m, 0.01, 1000,
                   "the camera's height above the ground, metres");
    c.param_double("pitch_deg", defaults.pitch_deg, -89, 89,
                   "the camera's pitch below the horizontal, degrees (nose down positive)");
    c.param_double("max_depth_m", defaults.max_depth_m, 0.1, 1e6,
                   "ground farther than this gets no depth (the horizon's rows)");
    c.param_int("keyframe_every", 1, 1, 1000000, "a keyframe every this many frames");
    return c;
  }

  trailscope::Status configure(const trailscope::Params& p, trailscope::NodeContext&) override {
    model_.camera_height_m = p.get_double("camera_height_m");
    model_.pitch_deg = p.get_double("pitch_deg");
    model_.max_depth_m = p.get_double("max_depth_m");
    keyframe_every_ = p.get_int("keyframe_every");
    std::string why;
    if (!model_.IsValid(&why)) return trailscope::Status::Error(why);
    return trailscope::Status::Ok();
  }

  trailscope::Status process(trailscope::Inputs& in, trailscope::Outputs& out) override {
    auto frame = in.get(kFrames);
    if (!frame->camera)  // an error, not data: no depth can be made without intrinsics
      return trailscope::Status::Error("frame " + std::to_string(frame->seq) +
                                       " has no camera: the model needs its intrinsics");
    // A pose on every frame, as the role asks (ground_ransac takes poses with sync: exact). The
    // model knows the camera's height and pitch but not where it is: tracking is lost, with the
    // reason, and T_world_cam stays the identity.
    auto pose = std::make_shared<trailscope::CameraPose>();
    pose->tracking = trailscope::TrackingState::kLost;
    pose->reason = "flat_ground_depth does not track: the pose is unknown";
    const bool keyframe = frame->seq % keyframe_every_ == 0;
    pose->keyframe = keyframe;
    out.emit(kPoses, pose);  // seq and t_ns unset: emit stamps the frame's
    if (!keyframe) return trailscope::Status::Ok();

    auto kf = std::make_shared<trailscope::Keyframe>();
    kf->id = next_id_++;  // unique and increasing within the run
    kf->revision = 0;
    kf->final = true;                                // this model never improves a keyframe
    kf->density = trailscope::DepthDensity::kDense;  // every ground pixel in range has depth
    kf->bgr = frame->bgr, kf->grey = frame->grey, kf->camera = frame->camera;
    kf->idepth = FlatGroundInverseDepth(model_, frame->camera->pinhole());
    // idepth_var stays empty: no variance is known, and consumers accept every estimate then.
    out.emit(kKeyframes, kf);
    return trailscope::Status::Ok();
  }

 private:
  FlatGroundModel model_;
  int64_t keyframe_every_ = 1;
  int64_t next_id_ = 0;
};

}  // namespace flat_ground_depth

TRAILSCOPE_PLUGIN_WITH_INFO(
    "flat_ground_depth", "0.1.0",
    "example depth source: a flat ground seen from a known height and pitch", "",
    TRAILSCOPE_NODE_CLASS(flat_ground_depth::FlatGroundDepth))
