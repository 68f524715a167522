// controller_trail node: the drone's commands from the trail estimate, the ground plane and the
// validator's verdict (issue 21), on the TrailController core. It runs on every frame; with
// `straight` it flies straight ahead (the no-detector baseline).
#include <trailscope/option_binder.h>
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <memory>

#include "trailscope/controller/trail_controller.h"

namespace trailscope::controller {
namespace {

using O = ControllerOptions;

const OptionBinder<O>& binder() {
  static const OptionBinder<O> b = [] {
    OptionBinder<O> b;
    b.real(
        "cruise_speed_mps", [](O& o) -> double& { return o.cruise_speed_mps; }, 0, 20,
        "forward speed on a trail the validator accepts");
    b.real(
        "compromised_factor", [](O& o) -> double& { return o.compromised_factor; }, 0, 1,
        "forward speed x this when the validator says compromised");
    b.real(
        "no_trail_speed_mps", [](O& o) -> double& { return o.no_trail_speed_mps; }, 0, 20,
        "forward speed while no valid trail estimate is seen");
    b.real(
        "min_speed_mps", [](O& o) -> double& { return o.min_speed_mps; }, 0.01, 20,
        "floor of the forward speed (never zero: a flight cannot stall)");
    b.real(
        "yaw_gain", [](O& o) -> double& { return o.yaw_gain; }, 0, 100,
        "yaw rate (rad/s) per rad of bearing to the centroid's ground point");
    b.real(
        "direction_gain", [](O& o) -> double& { return o.direction_gain; }, 0, 100,
        "yaw rate (rad/s) per rad of the trail's image direction");
    b.real(
        "max_yaw_rate_rps", [](O& o) -> double& { return o.max_yaw_rate_rps; }, 0.01, 10,
        "|yaw rate| limit, rad/s");
    b.real(
        "lateral_gain", [](O& o) -> double& { return o.lateral_gain; }, 0, 100,
        "lateral velocity (m/s) per m of sideways distance to the centroid's ground point");
    b.real(
        "max_lateral_mps", [](O& o) -> double& { return o.max_lateral_mps; }, 0, 10,
        "|lateral velocity| limit, m/s");
    b.real(
        "height_m", [](O& o) -> double& { return o.height_m; }, 0.01, 100,
        "the drone's height above the ground (its altimeter), for sideways distances");
    b.real(
        "default_pitch_rad", [](O& o) -> double& { return o.default_pitch_rad; }, -1.5, 1.5,
        "camera pitch below the horizon when no ground plane is connected or valid");
    b.real(
        "max_plane_deviation_rad", [](O& o) -> double& { return o.max_plane_deviation_rad; }, 0,
        3.1416,
        "a ground plane whose up is farther than this from default_pitch_rad's is not used (the "
        "pitch is)");
    return b;
  }();
  return b;
}

class ControllerTrailNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<Frame> kFrames{"frames"};
  static constexpr InputPort<TrailEstimate> kTrail{"trail"};
  static constexpr InputPort<GroundEstimate> kGround{"ground"};
  static constexpr InputPort<Validation> kValidation{"validation"};
  static constexpr OutputPort<DroneCommand> kCommands{"commands"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "controller_trail";
    c.doc =
        "drone commands (yaw rate, lateral velocity, forward speed) from the trail estimate, "
        "ground "
        "plane and validation";
    c.input(kFrames, "every frame (runs the node; its camera gives the intrinsics)",
            SyncPolicy::kTrigger);
    c.input(kTrail, "the detector's estimate (absent: no trail seen)", SyncPolicy::kExact, false);
    c.input(kGround, "the ground plane, for the pitch of the camera", SyncPolicy::kLatestBefore,
            false)
        .max_age_ms = 2000;
    c.input(kValidation, "the validator's verdict: compromised slows the drone", SyncPolicy::kExact,
            false);
    c.output(kCommands, "the commands for the next frame period");
    c.param_bool("straight", false,
                 "ignore the trail and fly straight ahead at cruise speed (the no-detector "
                 "baseline; trailscope fly sets it for a config without a detector)");
    binder().declare(&c);
    return c;
  }

  Status configure(const Params& p, NodeContext& ctx) override {
    const O o = binder().apply(p);
    std::string err;
    if (!binder().IsValid(o, p, &err)) return Status::Error(err);
    core_ = std::make_unique<TrailController>(o);
    straight_ = p.get_bool("straight");
    ctx_ = &ctx;
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    auto frame = in.get(kFrames);
    std::shared_ptr<const CameraModel> cam = frame->camera ? frame->camera : ctx_->camera();
    PinholeCamera k;
    if (cam) k = cam->pinhole();
    TrailObservation t;
    t.connected = !straight_;
    if (auto trail = in.get(kTrail)) {
      t.valid = trail->valid;
      t.u = trail->centroid.x, t.v = trail->centroid.y, t.direction_rad = trail->direction_rad;
      // Estimates at another size than the frame (none today) would be scaled to it.
      if (trail->image_size.width > 0 && trail->image_size.width != frame->bgr.cols) {
        const double s = static_cast<double>(frame->bgr.cols) / trail->image_size.width;
        t.u *= s, t.v *= s;
      }
    }
    GroundObservation g;
    if (auto ground = in.get(kGround)) g.valid = ground->valid, g.n = ground->plane.n;
    Verdict verdict = Verdict::kNone;
    if (auto v = in.get(kValidation))
      verdict = v->status == ValidationStatus::kOk            ? Verdict::kOk
                : v->status == ValidationStatus::kCompromised ? Verdict::kCompromised
                                                              : Verdict::kNo3d;
    const Command c = core_->Step(t, g, k, verdict);
    auto cmd = std::make_shared<DroneCommand>();
    cmd->seq = frame->seq, cmd->t_ns = frame->t_ns;
    cmd->forward_mps = c.forward_mps, cmd->lateral_mps = c.lateral_mps;
    cmd->yaw_rate_rps = c.yaw_rate_rps, cmd->mode = c.mode;
    out.emit(kCommands, cmd);
    return Status::Ok();
  }

 private:
  std::unique_ptr<TrailController> core_;
  NodeContext* ctx_ = nullptr;
  bool straight_ = false;
};

}  // namespace
}  // namespace trailscope::controller

TRAILSCOPE_PLUGIN("controller_trail", "0.1.0",
                  TRAILSCOPE_NODE_CLASS(trailscope::controller::ControllerTrailNode))
