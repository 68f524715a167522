#include "trailscope/records/summary_json.h"

#include <fstream>
#include <ostream>
#include <sstream>

#include "json_document.h"
#include "trailscope/records/json_writer.h"
#include "trailscope/records/read_error.h"

namespace trailscope::records {

SummaryRecord ParseSummaryJson(const std::string& text, const std::string& name) {
  const internal::JsonSource source{name, 1};
  const internal::JsonObject o(internal::ParseJson(text, source), source, "");
  SummaryRecord s;
  s.frames = o.Int("frames");
  s.keyframes = o.Int("keyframes");
  s.dropped = o.Int("dropped");
  s.wall_s = o.Number("wall_s");
  if (o.HasValue("ok")) s.ok = o.Bool("ok");
  if (const auto error = o.OptionalString("error")) s.error = *error;
  const internal::JsonObject nodes = o.Object("nodes");
  for (const auto& entry : nodes.node()) {
    const std::string id = entry.first.as<std::string>();
    const internal::JsonObject n = nodes.Object(id);
    NodeTimingRecord t;
    if (const auto node = n.OptionalString("node")) t.node = *node;
    t.calls = n.Int("calls");
    if (n.HasValue("errors")) t.errors = n.Int("errors");
    if (n.HasValue("dropped")) t.dropped = n.Int("dropped");
    t.mean_ms = n.Number("mean_ms");
    t.p50_ms = n.Number("p50_ms");
    t.p95_ms = n.Number("p95_ms");
    t.max_ms = n.Number("max_ms");
    if (n.HasValue("latency_p50_ms")) t.latency_p50_ms = n.Number("latency_p50_ms");
    if (n.HasValue("latency_p95_ms")) t.latency_p95_ms = n.Number("latency_p95_ms");
    if (n.HasValue("stages")) {
      const internal::JsonObject stages = n.Object("stages");
      for (const auto& st : stages.node()) {
        const std::string name = st.first.as<std::string>();
        const internal::JsonObject one = stages.Object(name);
        StageTimingRecord r;
        r.calls = one.Int("calls");
        r.mean_ms = one.Number("mean_ms");
        r.total_ms = one.Number("total_ms");
        t.stages[name] = r;
      }
    }
    s.nodes[id] = t;
  }
  return s;
}

SummaryRecord ReadSummaryJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ReadError(path, 0, "cannot open summary file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseSummaryJson(text.str(), path);
}

void WriteSummaryJson(std::ostream& out, const SummaryRecord& s) {
  JsonWriterOptions options;
  options.indent = 2;
  JsonWriter w(out, options);
  w.BeginObject();
  w.Key("frames").Int(s.frames);
  w.Key("keyframes").Int(s.keyframes);
  w.Key("dropped").Int(s.dropped);
  w.Key("wall_s").Double(s.wall_s, 3);
  w.Key("ok").Bool(s.ok);
  if (!s.ok) w.Key("error").String(s.error);
  w.Key("nodes").BeginObject();
  for (const auto& [id, t] : s.nodes) {
    w.Key(id).BeginObject();
    if (!t.node.empty()) w.Key("node").String(t.node);
    w.Key("calls").Int(t.calls);
    w.Key("errors").Int(t.errors);
    w.Key("dropped").Int(t.dropped);
    w.Key("mean_ms").Double(t.mean_ms, 3);
    w.Key("p50_ms").Double(t.p50_ms, 3);
    w.Key("p95_ms").Double(t.p95_ms, 3);
    w.Key("max_ms").Double(t.max_ms, 3);
    w.Key("latency_p50_ms").Double(t.latency_p50_ms, 3);
    w.Key("latency_p95_ms").Double(t.latency_p95_ms, 3);
    if (!t.stages.empty()) {
      w.Key("stages").BeginObject();
      for (const auto& [name, r] : t.stages) {
        w.Key(name).BeginObject();
        w.Key("calls").Int(r.calls);
        w.Key("mean_ms").Double(r.mean_ms, 3);
        w.Key("total_ms").Double(r.total_ms, 3);
        w.EndObject();
      }
      w.EndObject();
    }
    w.EndObject();
  }
  w.EndObject();
  w.EndObject();
  out << '\n';
}

}  // namespace trailscope::records
