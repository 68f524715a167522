#include "trailscope/records/flight_json.h"

#include <fstream>
#include <sstream>

#include "json_document.h"
#include "trailscope/records/read_error.h"

namespace trailscope::records {

FlightRecord ParseFlightJson(const std::string& text, const std::string& name) {
  const internal::JsonSource source{name, 1};
  const internal::JsonObject o(internal::ParseJson(text, source), source, "");
  FlightRecord f;
  f.distance_m = o.Number("distance_m");
  f.end_reason = o.String("end_reason");
  f.time_s = o.Number("time_s");
  f.mean_offset_m = o.Number("mean_offset_m");
  f.length_m = o.Number("length_m");
  f.reached_end = o.Bool("reached_end");
  f.frames = o.Int("frames");
  if (f.end_reason != "left_trail" && f.end_reason != "collision" &&
      f.end_reason != "end_of_world" && f.end_reason != "timeout")
    throw ReadError(name, 0,
                    "'end_reason' must be left_trail, collision, end_of_world or timeout, not '" +
                        f.end_reason + "'");
  return f;
}

FlightRecord ReadFlightJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ReadError(path, 0, "cannot open flight file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseFlightJson(text.str(), path);
}

}  // namespace trailscope::records
