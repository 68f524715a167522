#include "trailscope/records/frames_jsonl.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "trailscope/records/read_error.h"

namespace trailscope::records {
namespace {

// A full line with every member, and a line with the optional members null (and trail's
// obstacles_seq missing, as in files written before it).
const char kFull[] =
    R"({"seq":42,"t_ns":1305031453359684000,"keyframe":true,"tracking":"ok",)"
    R"("pose":{"t":[1.5,-2,3e-2],"q":[0,0,0.7071067811865476,0.7071067811865476],"s":2.5E+0},)"
    R"("ground":{"valid":true,"n":[0.01,-0.99,-0.1],"d":1.25,"pitch_rad":0.1,"roll_rad":-0.01,)"
    R"("horizon_row":-12.5,"age_frames":3},)"
    R"("trail":{"valid":true,"centroid":[320.5,400],"bbox":[300,350,40,100],)"
    R"("direction_rad":-0.25,"peak":0.93,"area_px":4000,"obstacles_seq":40},)"
    R"("validation":{"status":"compromised","confidence":0.5,"conflict_fraction":0.125},)"
    R"("timings_ms":{"source":1.25,"detector":12.5,"depth_lsd":null}})";
const char kNulls[] =
    R"({"seq":43,"t_ns":-5,"keyframe":false,"tracking":null,"pose":null,"ground":null,)"
    R"("trail":{"valid":false,"centroid":[null,null],"bbox":[0,0,0,0],"direction_rad":null,)"
    R"("peak":0,"area_px":0},"validation":null,"timings_ms":{},"future_key":[1,{"x":2}]})";

std::vector<FrameRecord> Parse(const std::string& text) {
  std::istringstream in(text);
  return ParseFramesJsonl(in, "run/frames.jsonl");
}

std::string ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const ReadError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FramesJsonlTest, ParsesNestedObjectsArraysAndNumbers) {
  const auto frames = Parse(std::string(kFull) + "\n\n" + kNulls + "\n");
  ASSERT_EQ(frames.size(), 2u);
  const FrameRecord& f = frames[0];
  EXPECT_EQ(f.seq, 42);
  EXPECT_EQ(f.t_ns, 1305031453359684000);
  EXPECT_TRUE(f.keyframe);
  ASSERT_TRUE(f.tracking.has_value());
  EXPECT_EQ(*f.tracking, TrackingState::kOk);
  ASSERT_TRUE(f.pose.has_value());
  EXPECT_EQ(f.pose->t, Eigen::Vector3d(1.5, -2, 0.03));
  EXPECT_DOUBLE_EQ(f.pose->q.z(), 0.7071067811865476);
  EXPECT_DOUBLE_EQ(f.pose->q.w(), 0.7071067811865476);
  EXPECT_EQ(f.pose->s, 2.5);
  ASSERT_TRUE(f.ground.has_value());
  EXPECT_EQ(f.ground->plane.n, Eigen::Vector3d(0.01, -0.99, -0.1));
  EXPECT_EQ(f.ground->horizon_row, -12.5);
  EXPECT_EQ(f.ground->age_frames, 3);
  ASSERT_TRUE(f.trail.has_value());
  EXPECT_EQ(f.trail->bbox[3], 100);
  EXPECT_EQ(f.trail->centroid[0], 320.5);
  EXPECT_EQ(f.trail->direction_rad, -0.25);
  EXPECT_EQ(f.trail->obstacles_seq, 40);
  EXPECT_EQ(f.validation->status, ValidationStatus::kCompromised);
  EXPECT_EQ(f.validation->conflict_fraction, 0.125);
  ASSERT_EQ(f.timings_ms.size(), 3u);
  EXPECT_EQ(f.timings_ms.at("detector"), 12.5);
  EXPECT_TRUE(std::isnan(f.timings_ms.at("depth_lsd")));

  const FrameRecord& g = frames[1];
  EXPECT_EQ(g.t_ns, -5);
  EXPECT_FALSE(g.tracking.has_value());
  EXPECT_FALSE(g.pose.has_value());
  EXPECT_FALSE(g.ground.has_value());
  EXPECT_FALSE(g.validation.has_value());
  ASSERT_TRUE(g.trail.has_value());
  EXPECT_FALSE(g.trail->valid);
  EXPECT_TRUE(std::isnan(g.trail->centroid[1]));
  EXPECT_TRUE(std::isnan(g.trail->direction_rad));
  EXPECT_EQ(g.trail->obstacles_seq, -1);
  EXPECT_TRUE(g.timings_ms.empty());
}

TEST(FramesJsonlTest, MissingOptionalMembersAreAbsent) {
  const auto frames = Parse(R"({"seq":0,"t_ns":0,"keyframe":false})");
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_FALSE(frames[0].trail.has_value());
  EXPECT_FALSE(frames[0].tracking.has_value());
}

TEST(FramesJsonlTest, ErrorsNameFileLineAndKey) {
  const std::string ok = R"({"seq":0,"t_ns":0,"keyframe":false})";
  EXPECT_EQ(ErrorOf(ok + "\n" + R"({"seq":1,"t_ns":0 "keyframe":false})"),
            "run/frames.jsonl:2: malformed JSON at column 19: expected ',' or '}' in an object");
  EXPECT_EQ(ErrorOf(ok + "\n\n" + R"({"t_ns":0,"keyframe":false})"),
            "run/frames.jsonl:3: 'seq' is missing");
  EXPECT_EQ(ErrorOf(R"({"seq":"7","t_ns":0,"keyframe":false})"),
            "run/frames.jsonl:1: 'seq' must be an integer");
  EXPECT_EQ(ErrorOf(R"({"seq":7.5,"t_ns":0,"keyframe":false})"),
            "run/frames.jsonl:1: 'seq' must be an integer");
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":"yes"})"),
            "run/frames.jsonl:1: 'keyframe' must be true or false");
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":true,"tracking":"great"})"),
            "run/frames.jsonl:1: 'tracking' must be \"ok\", \"lost\", \"initializing\" or null");
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":true,"validation":{"status":"fine",)"
                    R"("confidence":1,"conflict_fraction":0}})"),
            "run/frames.jsonl:1: 'validation.status' must be \"ok\", \"compromised\" or \"no_3d\"");
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":true,"trail":{"valid":true,)"
                    R"("centroid":[1,2],"bbox":[1,2,3],"direction_rad":0,"peak":1,"area_px":1}})"),
            "run/frames.jsonl:1: 'trail.bbox' must be an array of 4 numbers");
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":true,"pose":{"t":[0,0,0],"q":[0,0,0,1]}})"),
            "run/frames.jsonl:1: 'pose.s' is missing");
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":true,"ground":[1]})"),
            "run/frames.jsonl:1: 'ground' must be an object");
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":true,"timings_ms":{"a":"fast"}})"),
            "run/frames.jsonl:1: 'timings_ms.a' must be a number or null");
  EXPECT_EQ(ErrorOf("[1,2]"), "run/frames.jsonl:1: expected a JSON object");
  // Valid JSON that yaml-cpp 0.7 cannot decode (a UTF-16 surrogate pair escape): still a ReadError
  // naming the line. JsonWriter never writes such escapes (it passes UTF-8 through).
  EXPECT_EQ(ErrorOf(ok + "\n" + R"({"seq":1,"t_ns":0,"keyframe":true,"x":"\ud83d\ude00"})")
                .rfind("run/frames.jsonl:2: JSON parse error: ", 0),
            0u);
  EXPECT_EQ(ErrorOf(R"({"seq":1,"t_ns":0,"keyframe":true,"x":1e999})"), "no error");  // ignored
  try {
    ReadFramesJsonl("/nonexistent/frames.jsonl");
    FAIL();
  } catch (const ReadError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/frames.jsonl: cannot open frames file");
  }
}

TEST(FramesJsonlTest, WriterRoundTripsEveryMember) {
  const FrameRecord in = Parse(kFull)[0];
  std::ostringstream out;
  WriteFrameRecord(out, in, -1);
  const std::string line = out.str();
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1);
  const auto back = Parse(line);
  ASSERT_EQ(back.size(), 1u);
  const FrameRecord& f = back[0];
  EXPECT_EQ(f.seq, in.seq);
  EXPECT_EQ(f.t_ns, in.t_ns);
  EXPECT_EQ(f.keyframe, in.keyframe);
  EXPECT_EQ(f.tracking, in.tracking);
  EXPECT_EQ(f.pose->t, in.pose->t);
  EXPECT_EQ(f.pose->q.coeffs(), in.pose->q.coeffs());
  EXPECT_EQ(f.pose->s, in.pose->s);
  EXPECT_EQ(f.ground->plane.n, in.ground->plane.n);
  EXPECT_EQ(f.ground->age_frames, in.ground->age_frames);
  EXPECT_EQ(f.trail->bbox, in.trail->bbox);
  EXPECT_EQ(f.trail->peak, in.trail->peak);
  EXPECT_EQ(f.trail->obstacles_seq, 40);
  EXPECT_EQ(f.validation->status, in.validation->status);
  EXPECT_EQ(f.timings_ms.at("source"), 1.25);
  EXPECT_TRUE(std::isnan(f.timings_ms.at("depth_lsd")));  // NaN → null → NaN

  const FrameRecord empty = Parse(kNulls)[0];
  std::ostringstream out2;
  WriteFrameRecord(out2, empty);
  EXPECT_EQ(
      out2.str(),
      R"({"seq":43,"t_ns":-5,"keyframe":false,"tracking":null,"pose":null,"ground":null,)"
      R"("trail":{"valid":false,"centroid":[null,null],"bbox":[0,0,0,0],"direction_rad":null,)"
      R"("peak":0,"area_px":0,"obstacles_seq":null},"validation":null,"timings_ms":{}})"
      "\n");
  EXPECT_FALSE(Parse(out2.str())[0].pose.has_value());
}

TEST(FramesJsonlTest, GroundReasonIsWrittenOnlyWhenThereIsNoPlane) {
  FrameRecord f;
  f.ground = GroundRecord();
  f.ground->reason = "no plane: 12 of 900 points fit";
  std::ostringstream out;
  WriteFrameRecord(out, f);
  EXPECT_NE(out.str().find(R"("reason":"no plane: 12 of 900 points fit")"), std::string::npos);
  EXPECT_EQ(Parse(out.str())[0].ground->reason, f.ground->reason);
  f.ground->valid = true;  // a stale reason next to a valid plane is not written
  std::ostringstream valid;
  WriteFrameRecord(valid, f);
  EXPECT_EQ(valid.str().find("reason"), std::string::npos);
  EXPECT_EQ(Parse(valid.str())[0].ground->reason, "");
}

TEST(FramesJsonlTest, TimingsUseFixedDecimals) {
  FrameRecord f;
  f.timings_ms["detector"] = 1.0 / 3.0;
  std::ostringstream out;
  WriteFrameRecord(out, f);
  EXPECT_NE(out.str().find(R"("timings_ms":{"detector":0.333}})"), std::string::npos) << out.str();
}

}  // namespace
}  // namespace trailscope::records
