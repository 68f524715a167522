#include "trailscope/records/flight_json.h"

#include <gtest/gtest.h>

#include "trailscope/records/read_error.h"

namespace trailscope::records {
namespace {

// What flight_scorer writes (plugins/flight_scorer/node.cpp), keys the reader does not need
// included.
TEST(FlightJsonTest, ReadsWhatTheScorerWrites) {
  const FlightRecord f = ParseFlightJson(R"({
  "distance_m": 40.1515,
  "end_reason": "left_trail",
  "time_s": 20.1600,
  "mean_offset_m": 0.3317,
  "length_m": 100.0000,
  "reached_end": false,
  "frames": 505,
  "commands": 504,
  "skipped": 0,
  "mean_latency_ms": 0.0000,
  "scenario": "distractors",
  "world_seed": 1,
  "config": "/work/fly/configs/paper.yaml"
})",
                                         "flight.json");
  EXPECT_DOUBLE_EQ(f.distance_m, 40.1515);
  EXPECT_EQ(f.end_reason, "left_trail");
  EXPECT_DOUBLE_EQ(f.time_s, 20.16);
  EXPECT_DOUBLE_EQ(f.mean_offset_m, 0.3317);
  EXPECT_DOUBLE_EQ(f.length_m, 100);
  EXPECT_FALSE(f.reached_end);
  EXPECT_EQ(f.frames, 505);
}

TEST(FlightJsonTest, AFlightWithoutAnEndIsAnErrorNamingTheFile) {
  const std::string no_end =
      R"({"distance_m": 0, "end_reason": null, "time_s": 0, "mean_offset_m": null,
          "length_m": null, "reached_end": false, "frames": 0})";
  try {
    ParseFlightJson(no_end, "runs/a/flight.json");
    FAIL();
  } catch (const ReadError& e) {
    EXPECT_EQ(e.file(), "runs/a/flight.json");
    EXPECT_NE(std::string(e.what()).find("end_reason"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseFlightJson(R"({"distance_m": 1, "end_reason": "crashed", "time_s": 1,
      "mean_offset_m": 0, "length_m": 20, "reached_end": false, "frames": 3})",
                               "flight.json"),
               ReadError);
  EXPECT_THROW(ReadFlightJson("/nonexistent/flight.json"), ReadError);
}

}  // namespace
}  // namespace trailscope::records
