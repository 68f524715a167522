// flight_scorer node: the score of a closed-loop flight (issue 21). It reads the source's
// gt_flight ground truth (graph validation lets only it and depth_oracle consume gt_* ports) and
// writes flight.jsonl (one line a frame) and, at the end, flight.json: distance_m along the main
// trail's centre line, end_reason (left_trail, collision, end_of_world, timeout), time_s,
// mean_offset_m, and what the flight was.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

namespace trailscope::scorer {
namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

std::string Quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) o += c;
  }
  return o + "\"";
}

class FlightScorerNode final : public Node {
 public:
  // The ports (trailscope/port.h): declared once, used by the contract and process().
  static constexpr InputPort<FlightState> kGtFlight{"gt_flight"};
  static NodeContract contract() {
    NodeContract c;
    c.name = "flight_scorer";
    c.doc = "scores a closed-loop flight from its ground truth: flight.json and flight.jsonl";
    c.input(kGtFlight, "the flight's ground truth of every frame", SyncPolicy::kTrigger);
    c.param_path("path", "", "flight.json to write (default: ${output}/flight.json)");
    c.param_string("scenario", "", "recorded in flight.json");
    c.param_int("world_seed", -1, -1, 1e15, "recorded in flight.json (-1: not recorded)");
    c.param_string("config", "", "recorded in flight.json");
    return c;
  }

  Status configure(const Params& p, NodeContext& ctx) override {
    std::string path = p.get_string("path");
    if (path.empty()) {
      const std::string out = ctx.variable("output");
      if (out.empty()) return Status::Error("flight_scorer: no 'path' and no --output");
      path = (std::filesystem::path(out) / "flight.json").string();
    }
    path_ = path;
    scenario_ = p.get_string("scenario"), config_ = p.get_string("config");
    world_seed_ = p.get_int("world_seed");
    const std::string lines = std::filesystem::path(path).replace_extension(".jsonl").string();
    trace_.open(lines, std::ios::trunc);
    if (!trace_) return Status::Error("flight_scorer: cannot write " + lines);
    return Status::Ok();
  }

  Status process(Inputs& in, Outputs&) override {
    auto f = in.get(kGtFlight);
    last_ = f;
    trace_ << "{\"seq\":" << f->seq << ",\"t_s\":" << Num(f->t_s) << ",\"x\":" << Num(f->x_m)
           << ",\"y\":" << Num(f->y_m) << ",\"z\":" << Num(f->z_m) << ",\"yaw\":" << Num(f->yaw_rad)
           << ",\"forward_mps\":" << Num(f->forward_mps)
           << ",\"lateral_mps\":" << Num(f->lateral_mps)
           << ",\"yaw_rate_rps\":" << Num(f->yaw_rate_rps)
           << ",\"distance_m\":" << Num(f->distance_m) << ",\"offset_m\":" << Num(f->offset_m)
           << ",\"clearance_m\":" << Num(f->clearance_m)
           << ",\"end_reason\":" << (f->end_reason.empty() ? "null" : Quoted(f->end_reason))
           << "}\n";
    if (!trace_) return Status::Error("flight_scorer: cannot write flight.jsonl");
    return Status::Ok();
  }

  Status finish(Outputs&) override {
    trace_.close();
    std::ofstream o(path_, std::ios::trunc);
    const FlightState* f = last_.get();
    o << "{\n  \"distance_m\": " << (f ? Num(f->distance_m) : "0")
      << ",\n  \"end_reason\": " << (f && !f->end_reason.empty() ? Quoted(f->end_reason) : "null")
      << ",\n  \"time_s\": " << (f ? Num(f->t_s) : "0")
      << ",\n  \"mean_offset_m\": " << (f ? Num(f->mean_offset_m) : "null")
      << ",\n  \"length_m\": " << (f ? Num(f->length_m) : "null")
      << ",\n  \"reached_end\": " << (f && f->end_reason == "end_of_world" ? "true" : "false")
      << ",\n  \"frames\": " << (f ? f->seq + 1 : 0)
      << ",\n  \"commands\": " << (f ? f->commands : 0)
      << ",\n  \"skipped\": " << (f ? f->skipped : 0)
      << ",\n  \"mean_latency_ms\": " << (f ? Num(f->mean_latency_ms) : "0")
      << ",\n  \"scenario\": " << Quoted(scenario_)
      << ",\n  \"world_seed\": " << (world_seed_ >= 0 ? std::to_string(world_seed_) : "null")
      << ",\n  \"config\": " << Quoted(config_) << "\n}\n";
    if (!o) return Status::Error("flight_scorer: cannot write " + path_);
    return Status::Ok();
  }

 private:
  std::string path_, scenario_, config_;
  int64_t world_seed_ = -1;
  std::ofstream trace_;
  std::shared_ptr<const FlightState> last_;
};

}  // namespace
}  // namespace trailscope::scorer

TRAILSCOPE_PLUGIN("flight_scorer", "0.1.0",
                  TRAILSCOPE_NODE_CLASS(trailscope::scorer::FlightScorerNode))
