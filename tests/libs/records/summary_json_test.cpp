#include "trailscope/records/summary_json.h"

#include <gtest/gtest.h>

#include <sstream>

#include "trailscope/records/read_error.h"

namespace trailscope::records {
namespace {

TEST(SummaryJsonTest, ReadsMultiLineSummary) {
  const SummaryRecord s = ParseSummaryJson(R"({
  "frames": 600, "keyframes": 21, "dropped": 0, "wall_s": 12.5,
  "nodes": {
    "detector": {"calls": 600, "mean_ms": 4.5, "p50_ms": 4.25, "p95_ms": 7.75, "max_ms": 1.2e1},
    "depth_lsd": {"calls": 600, "mean_ms": 30, "p50_ms": 28, "p95_ms": 55, "max_ms": 90}
  }
})",
                                           "summary.json");
  EXPECT_EQ(s.frames, 600);
  EXPECT_EQ(s.keyframes, 21);
  EXPECT_EQ(s.wall_s, 12.5);
  ASSERT_EQ(s.nodes.size(), 2u);
  EXPECT_EQ(s.nodes.at("detector").p95_ms, 7.75);
  EXPECT_EQ(s.nodes.at("detector").max_ms, 12.0);
  EXPECT_EQ(s.nodes.at("depth_lsd").calls, 600);
  // Older summaries without ok / errors / dropped / latencies read with the defaults.
  EXPECT_TRUE(s.ok);
  EXPECT_EQ(s.nodes.at("detector").errors, 0);
  EXPECT_EQ(s.nodes.at("detector").latency_p95_ms, 0.0);
  EXPECT_EQ(s.nodes.at("detector").node, "");
}

TEST(SummaryJsonTest, ErrorsNameTheLine) {
  try {
    ParseSummaryJson("{\n  \"frames\": 1,\n  \"keyframes\": ,\n}", "summary.json");
    FAIL();
  } catch (const ReadError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("summary.json:3: malformed JSON"), std::string::npos);
  }
  try {
    ParseSummaryJson(R"({"frames":1,"keyframes":0,"dropped":0,"wall_s":1,"nodes":{"a":{}}})",
                     "summary.json");
    FAIL();
  } catch (const ReadError& e) {
    EXPECT_EQ(std::string(e.what()), "summary.json:1: 'nodes.a.calls' is missing");
  }
}

TEST(SummaryJsonTest, WriterRoundTrips) {
  SummaryRecord s;
  s.frames = 10;
  s.keyframes = 2;
  s.dropped = 1;
  s.wall_s = 0.5;
  s.ok = false;
  s.error = "node 'depth' (depth_lsd) failed at frame 3";
  s.nodes["b"] = {"depth_lsd", 10, 2, 3, 1.5, 1.25, 2.75, 3.125, 40.5, 80.25, {}};
  s.nodes["a"] = {"", 10, 0, 0, 0.25, 0.25, 0.5, 0.75, 0, 0, {}};
  s.nodes["b"].stages["tracking"] = {7, 2.5, 17.5};
  s.nodes["b"].stages["keyframe"] = {1, 40.125, 40.125};
  std::ostringstream out;
  WriteSummaryJson(out, s);
  const SummaryRecord back = ParseSummaryJson(out.str(), "written");
  EXPECT_EQ(back.frames, 10);
  EXPECT_EQ(back.dropped, 1);
  EXPECT_EQ(back.wall_s, 0.5);
  EXPECT_FALSE(back.ok);
  EXPECT_EQ(back.error, s.error);
  EXPECT_EQ(back.nodes.at("b").node, "depth_lsd");
  EXPECT_EQ(back.nodes.at("b").errors, 2);
  EXPECT_EQ(back.nodes.at("b").dropped, 3);
  EXPECT_EQ(back.nodes.at("b").max_ms, 3.125);
  EXPECT_EQ(back.nodes.at("a").p95_ms, 0.5);
  EXPECT_EQ(back.nodes.at("b").latency_p50_ms, 40.5);
  EXPECT_EQ(back.nodes.at("b").latency_p95_ms, 80.25);
  ASSERT_EQ(back.nodes.at("b").stages.size(), 2u);
  EXPECT_EQ(back.nodes.at("b").stages.at("tracking").calls, 7);
  EXPECT_EQ(back.nodes.at("b").stages.at("tracking").mean_ms, 2.5);
  EXPECT_EQ(back.nodes.at("b").stages.at("keyframe").total_ms, 40.125);
  EXPECT_TRUE(back.nodes.at("a").stages.empty());
  EXPECT_EQ(out.str().find("\"stages\"", out.str().find("\"a\"")),
            out.str().find("\"stages\"", out.str().find("\"b\"")));  // none written for a
  EXPECT_EQ(out.str().find("\"node\": \"\""), std::string::npos);    // no empty class written
  EXPECT_LT(out.str().find("\"a\""), out.str().find("\"b\""));       // ids in order
}

}  // namespace
}  // namespace trailscope::records
