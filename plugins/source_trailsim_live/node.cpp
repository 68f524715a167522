// source_trailsim_live node: the closed-loop source (issue 21). It flies a simple drone
// (DroneModel) through a trailsim world on the commands that come back from the controller
// through a back edge, renders each frame at the resulting pose (one frame period of simulated
// time per frame, whatever rendering costs) and emits the ground truth on gt_* ports, which graph
// validation lets only depth_oracle and the flight scorer consume. The flight ends (end of stream)
// on the frame after the FlightMonitor says it ended; that frame's gt_flight carries the reason.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "trailscope/live/drone_model.h"
#include "trailscope/live/flight_monitor.h"
#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/renderer.h"

namespace trailscope::live {
namespace {

class SourceTrailsimLiveNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<trailscope::DroneCommand> kCommands{"commands"};
  static constexpr OutputPort<Frame> kFrames{"frames"};
  static constexpr OutputPort<CameraPose> kGtPoses{"gt_poses"};
  static constexpr OutputPort<DepthImage> kGtDepth{"gt_depth"};
  static constexpr OutputPort<FlightState> kGtFlight{"gt_flight"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "source_trailsim_live";
    c.doc =
        "closed-loop trailsim flight: renders the frame at the pose the controller's commands "
        "fly to; ground truth on gt_* ports";
    c.input(kCommands,
            "the controller's commands (connect as a back edge); absent: keep the "
            "last, at first straight ahead at speed_mps",
            SyncPolicy::kExact, false);
    c.output(kFrames, "the rendered frame (image effects of the scenario applied)");
    c.output(kGtPoses, "ground truth: the camera pose T_world_cam of the frame");
    c.output(kGtDepth, "ground truth: depth along the optical axis, metres");
    c.output(kGtFlight, "ground truth: progress, offset, clearance and the end of the flight");
    c.param_string("scenario", "curved", "trailsim scenario (straight, curved, fork, ...)");
    c.param_int("seed", 1, 0, 1e15, "world seed");
    c.param_double("length_m", 100, 0.5, 1e5, "flight length along the trail: the world's end");
    c.param_int("width", 320, 16, 8192, "image width");
    c.param_int("height", 240, 16, 8192, "image height");
    c.param_double("fps", 25, 1, 1000, "frame rate (simulated time per frame = 1 / fps)");
    c.param_double("speed_mps", DroneOptions().speed_mps, 0, 50,
                   "initial forward speed (until the first command)");
    c.param_double("max_speed_mps", DroneOptions().max_speed_mps, 0.01, 50, "|forward| limit");
    c.param_double("max_lateral_mps", DroneOptions().max_lateral_mps, 0, 50, "|lateral| limit");
    c.param_double("max_yaw_rate_rps", DroneOptions().max_yaw_rate_rps, 0.01, 20,
                   "|yaw rate| limit, rad/s");
    c.param_double("response_s", DroneOptions().response_s, 0, 10,
                   "time constant of the first-order response to a command");
    c.param_double("height_m", DroneOptions().height_m, 0.5, 50, "camera height above the terrain");
    c.param_double("start_arc_m", -1, -1, 1e5,
                   "trail arc length where the flight starts (-1: the scenario's)");
    c.param_bool("effects", true, "apply the scenario's image effects (never to ground truth)");
    c.param_double("off_trail_margin_m", MonitorOptions().off_trail_margin_m, 0, 100,
                   "off the trail: farther than half the trail width plus this from its centre");
    c.param_double("off_trail_s", MonitorOptions().off_trail_s, 0, 1e4,
                   "... for longer than this ends the flight (left_trail)");
    c.param_double("collision_m", MonitorOptions().collision_m, 0, 100,
                   "the camera this near an object ends the flight (collision)");
    c.param_string("latency_nodes", "",
                   "simulated realtime: comma-separated node ids whose measured time on a frame "
                   "delays its command and skips the camera frames meanwhile (empty: off, every "
                   "frame's command acts on the next frame)");
    c.param_double("time_limit_s", 0, 0, 1e7,
                   "ends the flight (timeout); 0: twice the time at speed_mps, plus 30 s");
    return c;
  }

  Status configure(const Params& p, NodeContext& ctx) override {
    ctx_ = &ctx;
    try {
      trailsim::ScenarioParams sp = trailsim::scenario_by_name(p.get_string("scenario"));
      sp.flight.fps = p.get_double("fps");
      sp.flight.speed_mps = p.get_double("speed_mps");
      if (p.get_double("start_arc_m") >= 0) sp.flight.start_arc_m = p.get_double("start_arc_m");
      if (!p.get_bool("effects")) sp.effects = trailsim::EffectParams{};
      world_ = std::make_unique<trailsim::World>(trailsim::MakeWorldForLength(
          sp, static_cast<uint64_t>(p.get_int("seed")), p.get_double("length_m")));
      camera_ = trailsim::camera_for_size(static_cast<int>(p.get_int("width")),
                                          static_cast<int>(p.get_int("height")));
    } catch (const std::exception& e) {
      return Status::Error(std::string("source_trailsim_live: ") + e.what());
    }
    DroneOptions d;
    d.speed_mps = p.get_double("speed_mps");
    d.max_speed_mps = p.get_double("max_speed_mps");
    d.max_lateral_mps = p.get_double("max_lateral_mps");
    d.max_yaw_rate_rps = p.get_double("max_yaw_rate_rps");
    d.response_s = p.get_double("response_s");
    d.height_m = p.get_double("height_m");
    MonitorOptions m;
    m.off_trail_margin_m = p.get_double("off_trail_margin_m");
    m.off_trail_s = p.get_double("off_trail_s");
    m.collision_m = p.get_double("collision_m");
    m.time_limit_s = p.get_double("time_limit_s");
    std::string err;
    if (!d.IsValid(&err) || !m.IsValid(&err)) return Status::Error(err);
    fps_ = p.get_double("fps");
    {
      std::stringstream ids(p.get_string("latency_nodes"));
      for (std::string id; std::getline(ids, id, ',');)
        if (!id.empty()) latency_nodes_.insert(id);
    }
    renderer_ = std::make_unique<trailsim::Renderer>(*world_, camera_);
    drone_ = std::make_unique<DroneModel>(*world_, d);
    drone_->Start(world_->params.flight.start_arc_m);
    monitor_ =
        std::make_unique<FlightMonitor>(*world_, m, world_->params.flight.start_arc_m, d.speed_mps);
    command_.forward_mps = d.speed_mps;
    // The frames' camera: the graph's when it has one of this size, else the renderer's own.
    if (auto cam = ctx.camera()) {
      if (cam->width != camera_.width || cam->height != camera_.height)
        return Status::Error("the graph's camera (" + cam->source + ") is " +
                             std::to_string(cam->width) + "x" + std::to_string(cam->height) +
                             " but source_trailsim_live renders " + std::to_string(camera_.width) +
                             "x" + std::to_string(camera_.height));
      frame_camera_ = cam;
    } else {
      auto cam_model = std::make_shared<CameraModel>();
      cam_model->width = camera_.width, cam_model->height = camera_.height;
      cam_model->fx = camera_.fx, cam_model->fy = camera_.fy;
      cam_model->cx = camera_.cx, cam_model->cy = camera_.cy;
      cam_model->source = "source_trailsim_live";
      frame_camera_ = cam_model;
    }
    ctx.set_expected_frames(
        static_cast<int64_t>(std::ceil(world_->travel_m / std::max(d.speed_mps, 0.1) * fps_)));
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs& out) override {
    if (ended_) return Status::EndOfStream();
    if (next_ > 0) {
      // The command the controller gave for the previous frame (a back edge), or the last one.
      VelocityCommand next = command_;
      if (auto c = in.get(kCommands)) {
        next.forward_mps = c->forward_mps;
        next.lateral_mps = c->lateral_mps;
        next.yaw_rate_rps = c->yaw_rate_rps;
        ++commands_;
      }
      if (latency_nodes_.empty()) {
        command_ = next;
        drone_->Step(command_, 1.0 / fps_);
        ++tick_;
        monitor_->Update(drone_->CameraPose().translation(), tick_ / fps_);
      } else {
        // Simulated realtime: the pipeline took L (its nodes' measured time on the last frame)
        // to answer the frame; the command acts from t + L, and the camera ticks while the
        // pipeline was busy are frames it could not take (skipped, but flown and monitored).
        const double t_last = tick_ / fps_;
        double latency_s = 0;
        for (const auto& [node, ms] : ctx_->frame_timings(next_ - 1))
          if (latency_nodes_.count(node)) latency_s += ms / 1000.0;
        const double t_act = t_last + latency_s;
        const int64_t first_tick = tick_;
        do {
          const double t0 = tick_ / fps_, t1 = (tick_ + 1) / fps_;
          if (t_act > t0 && t_act < t1) {  // the command switches within this period
            drone_->Step(command_, t_act - t0);
            command_ = next;
            drone_->Step(command_, t1 - t_act);
          } else {
            if (t_act <= t0) command_ = next;
            drone_->Step(command_, t1 - t0);
          }
          ++tick_;
          if (monitor_->Update(drone_->CameraPose().translation(), tick_ / fps_).end !=
              EndReason::kNone)
            break;
        } while (tick_ / fps_ < t_act - 1e-9);
        command_ = next;
        skipped_ += tick_ - first_tick - 1;
        latency_sum_s_ += latency_s;
      }
    } else {
      monitor_->Update(drone_->CameraPose().translation(), 0.0);
    }
    const double t = tick_ / fps_;
    const Eigen::Isometry3d T = drone_->CameraPose();
    trailsim::RenderedFrame f = renderer_->render_pose(T, t, static_cast<int>(next_));
    if (trailsim::has_image_effects(world_->params.effects))
      trailsim::ApplyImageEffects(
          *renderer_, f, [this](double tt) { return drone_->CameraPoseAt(tt); }, &f.bgr);
    const FlightStatus& st = monitor_->status();
    ended_ = st.end != EndReason::kNone;

    const int64_t t_ns = static_cast<int64_t>(std::llround(t * 1e9));
    auto frame = std::make_shared<Frame>();
    frame->seq = next_, frame->t_ns = t_ns;
    frame->bgr = f.bgr;
    cv::cvtColor(f.bgr, frame->grey, cv::COLOR_BGR2GRAY);
    frame->camera = frame_camera_;
    out.emit(kFrames, frame);
    auto pose = std::make_shared<CameraPose>();
    pose->seq = next_, pose->t_ns = t_ns;
    pose->T_world_cam = Sim3(Eigen::Quaterniond(T.linear()), T.translation(), 1.0);
    pose->tracking = TrackingState::kOk;
    out.emit(kGtPoses, pose);
    auto depth = std::make_shared<DepthImage>();
    depth->seq = next_, depth->t_ns = t_ns;
    depth->depth_m = f.depth_m;
    out.emit(kGtDepth, depth);
    auto fs = std::make_shared<FlightState>();
    fs->seq = next_, fs->t_ns = t_ns;
    const DroneState& d = drone_->state();
    fs->t_s = t, fs->x_m = d.xy.x(), fs->y_m = d.xy.y(), fs->z_m = T.translation().z();
    fs->yaw_rad = d.yaw_rad, fs->forward_mps = d.forward_mps, fs->lateral_mps = d.lateral_mps;
    fs->yaw_rate_rps = d.yaw_rate_rps;
    fs->distance_m = st.distance_m, fs->offset_m = st.offset_m, fs->half_width_m = st.half_width_m;
    fs->clearance_m = st.clearance_m, fs->mean_offset_m = st.mean_offset_m;
    fs->length_m = world_->travel_m, fs->commands = commands_;
    fs->skipped = skipped_;
    fs->mean_latency_ms = next_ > 0 ? 1000.0 * latency_sum_s_ / next_ : 0.0;
    fs->end_reason = EndReasonName(st.end);
    out.emit(kGtFlight, fs);
    ++next_;
    return Status::Ok();
  }

 private:
  NodeContext* ctx_ = nullptr;
  std::unique_ptr<trailsim::World> world_;
  trailscope::PinholeCamera camera_;
  std::shared_ptr<const CameraModel> frame_camera_;
  std::unique_ptr<trailsim::Renderer> renderer_;
  std::unique_ptr<DroneModel> drone_;
  std::unique_ptr<FlightMonitor> monitor_;
  VelocityCommand command_;
  double fps_ = 25;
  int64_t next_ = 0, commands_ = 0, tick_ = 0, skipped_ = 0;  // tick_: camera periods flown
  double latency_sum_s_ = 0;
  std::set<std::string> latency_nodes_;
  bool ended_ = false;
};

}  // namespace
}  // namespace trailscope::live

TRAILSCOPE_PLUGIN("source_trailsim_live", "0.1.0",
                  TRAILSCOPE_NODE_CLASS(trailscope::live::SourceTrailsimLiveNode))
