#include "trailscope/records/frames_jsonl.h"

#include <fstream>
#include <ostream>

#include "json_document.h"
#include "pose_record_json.h"
#include "trailscope/records/read_error.h"

namespace trailscope::records {
namespace internal {

Sim3 ParsePose(const JsonObject& pose) {
  Sim3 p;
  pose.Numbers("t", p.t.data(), 3);
  double q[4];
  pose.Numbers("q", q, 4);
  p.q = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);  // file order x y z w
  p.s = pose.Number("s");
  return p;
}

}  // namespace internal

namespace {

using internal::JsonObject;

FrameRecord ParseFrame(const JsonObject& o) {
  FrameRecord f;
  f.seq = o.Int("seq");
  f.t_ns = o.Int("t_ns");
  f.keyframe = o.Bool("keyframe");
  if (const auto tracking = o.OptionalString("tracking")) {
    f.tracking = ParseTrackingState(*tracking);
    if (!f.tracking) o.Fail("tracking", "must be \"ok\", \"lost\", \"initializing\" or null");
  }
  if (const auto pose = o.OptionalObject("pose")) f.pose = internal::ParsePose(*pose);
  if (const auto g = o.OptionalObject("ground")) {
    GroundRecord r;
    r.valid = g->Bool("valid");
    g->Numbers("n", r.plane.n.data(), 3);
    r.plane.d = g->Number("d");
    r.pitch_rad = g->Number("pitch_rad");
    r.roll_rad = g->Number("roll_rad");
    r.horizon_row = g->Number("horizon_row");
    r.age_frames = g->Int("age_frames");
    if (const auto reason = g->OptionalString("reason")) r.reason = *reason;
    f.ground = r;
  }
  if (const auto t = o.OptionalObject("trail")) {
    TrailRecord r;
    r.valid = t->Bool("valid");
    t->Numbers("centroid", r.centroid.data(), 2);
    t->Numbers("bbox", r.bbox.data(), 4);
    r.direction_rad = t->Number("direction_rad");
    r.peak = t->Number("peak");
    r.area_px = t->Number("area_px");
    if (t->HasValue("obstacles_seq")) r.obstacles_seq = t->Int("obstacles_seq");
    f.trail = r;
  }
  if (const auto v = o.OptionalObject("validation")) {
    ValidationRecord r;
    const auto status = ParseValidationStatus(v->String("status"));
    if (!status) v->Fail("status", "must be \"ok\", \"compromised\" or \"no_3d\"");
    r.status = *status;
    r.confidence = v->Number("confidence");
    r.conflict_fraction = v->Number("conflict_fraction");
    f.validation = r;
  }
  if (const auto timings = o.OptionalObject("timings_ms")) {
    for (const auto& entry : timings->node()) {
      f.timings_ms[entry.first.as<std::string>()] = timings->Number(entry.first.as<std::string>());
    }
  }
  return f;
}

void WriteArray(JsonWriter& w, const double* values, size_t count) {
  w.BeginArray();
  for (size_t i = 0; i < count; ++i) w.Double(values[i]);
  w.EndArray();
}

}  // namespace

std::vector<FrameRecord> ParseFramesJsonl(std::istream& in, const std::string& name) {
  std::vector<FrameRecord> frames;
  internal::ForEachJsonLine(in, name,
                            [&](const JsonObject& o) { frames.push_back(ParseFrame(o)); });
  return frames;
}

std::vector<FrameRecord> ReadFramesJsonl(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ReadError(path, 0, "cannot open frames file");
  return ParseFramesJsonl(in, path);
}

void WritePoseValue(JsonWriter& w, const std::optional<Sim3>& pose) {
  if (!pose) {
    w.Null();
    return;
  }
  const double q[4] = {pose->q.x(), pose->q.y(), pose->q.z(), pose->q.w()};
  w.BeginObject();
  w.Key("t");
  WriteArray(w, pose->t.data(), 3);
  w.Key("q");
  WriteArray(w, q, 4);
  w.Key("s").Double(pose->s);
  w.EndObject();
}

void WriteFrameRecord(std::ostream& out, const FrameRecord& f, int timing_decimals) {
  JsonWriter w(out);
  w.BeginObject();
  w.Key("seq").Int(f.seq);
  w.Key("t_ns").Int(f.t_ns);
  w.Key("keyframe").Bool(f.keyframe);
  w.Key("tracking");
  if (f.tracking)
    w.String(ToString(*f.tracking));
  else
    w.Null();
  w.Key("pose");
  WritePoseValue(w, f.pose);
  w.Key("ground");
  if (f.ground) {
    const GroundRecord& g = *f.ground;
    w.BeginObject();
    w.Key("valid").Bool(g.valid);
    w.Key("n");
    WriteArray(w, g.plane.n.data(), 3);
    w.Key("d").Double(g.plane.d);
    w.Key("pitch_rad").Double(g.pitch_rad);
    w.Key("roll_rad").Double(g.roll_rad);
    w.Key("horizon_row").Double(g.horizon_row);
    w.Key("age_frames").Int(g.age_frames);
    if (!g.valid && !g.reason.empty()) w.Key("reason").String(g.reason);  // a user's first question
    w.EndObject();
  } else {
    w.Null();
  }
  w.Key("trail");
  if (f.trail) {
    const TrailRecord& t = *f.trail;
    w.BeginObject();
    w.Key("valid").Bool(t.valid);
    w.Key("centroid");
    WriteArray(w, t.centroid.data(), 2);
    w.Key("bbox");
    WriteArray(w, t.bbox.data(), 4);
    w.Key("direction_rad").Double(t.direction_rad);
    w.Key("peak").Double(t.peak);
    w.Key("area_px").Double(t.area_px);
    w.Key("obstacles_seq");
    if (t.obstacles_seq >= 0)
      w.Int(t.obstacles_seq);
    else
      w.Null();
    w.EndObject();
  } else {
    w.Null();
  }
  w.Key("validation");
  if (f.validation) {
    w.BeginObject();
    w.Key("status").String(ToString(f.validation->status));
    w.Key("confidence").Double(f.validation->confidence);
    w.Key("conflict_fraction").Double(f.validation->conflict_fraction);
    w.EndObject();
  } else {
    w.Null();
  }
  w.Key("timings_ms").BeginObject();
  for (const auto& [node, ms] : f.timings_ms) {
    w.Key(node);
    if (timing_decimals >= 0)
      w.Double(ms, timing_decimals);
    else
      w.Double(ms);
  }
  w.EndObject();
  w.EndObject();
  out << '\n';
}

}  // namespace trailscope::records
