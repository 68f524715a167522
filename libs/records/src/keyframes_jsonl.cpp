#include "trailscope/records/keyframes_jsonl.h"

#include <fstream>
#include <ostream>

#include "json_document.h"
#include "pose_record_json.h"
#include "trailscope/records/frames_jsonl.h"
#include "trailscope/records/json_writer.h"
#include "trailscope/records/read_error.h"

namespace trailscope::records {

std::vector<KeyframeRecord> ParseKeyframesJsonl(std::istream& in, const std::string& name) {
  std::vector<KeyframeRecord> keyframes;
  internal::ForEachJsonLine(in, name, [&](const internal::JsonObject& o) {
    KeyframeRecord k;
    k.id = o.Int("id");
    k.revision = o.Int("revision");
    k.final = o.Bool("final");
    k.seq = o.Int("seq");
    k.t_ns = o.Int("t_ns");
    if (const auto pose = o.OptionalObject("pose")) k.pose = internal::ParsePose(*pose);
    const auto density = ParseDepthDensity(o.String("density"));
    if (!density) o.Fail("density", "must be \"dense\", \"semi_dense\" or \"sparse\"");
    k.density = *density;
    k.points = o.Int("points");
    k.coverage = o.Number("coverage");
    keyframes.push_back(k);
  });
  return keyframes;
}

std::vector<KeyframeRecord> ReadKeyframesJsonl(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ReadError(path, 0, "cannot open keyframes file");
  return ParseKeyframesJsonl(in, path);
}

void WriteKeyframeRecord(std::ostream& out, const KeyframeRecord& k) {
  JsonWriter w(out);
  w.BeginObject();
  w.Key("id").Int(k.id);
  w.Key("revision").Int(k.revision);
  w.Key("final").Bool(k.final);
  w.Key("seq").Int(k.seq);
  w.Key("t_ns").Int(k.t_ns);
  w.Key("pose");
  WritePoseValue(w, k.pose);
  w.Key("density").String(ToString(k.density));
  w.Key("points").Int(k.points);
  w.Key("coverage").Double(k.coverage);
  w.EndObject();
  out << '\n';
}

}  // namespace trailscope::records
