// flight.json, the end of one closed-loop flight (`trailscope fly`; the flight_scorer plugin writes
// it, `trailscope eval` reads it back for its closed-loop table).
#pragma once

#include <cstdint>
#include <string>

namespace trailscope::records {

struct FlightRecord {
  double distance_m = 0;   // along the main trail's centre line
  std::string end_reason;  // left_trail, collision, end_of_world or timeout
  double time_s = 0;       // simulated time flown
  double mean_offset_m = 0;
  double length_m = 0;       // the world's trail length after the start
  bool reached_end = false;  // end_reason == end_of_world
  int64_t frames = 0;
};

// Throws ReadError naming the file (and the key) for missing keys, wrong types or bad JSON.
FlightRecord ParseFlightJson(const std::string& text, const std::string& name);
FlightRecord ReadFlightJson(const std::string& path);

}  // namespace trailscope::records
