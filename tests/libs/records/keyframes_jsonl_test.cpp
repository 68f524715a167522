#include "trailscope/records/keyframes_jsonl.h"

#include <gtest/gtest.h>

#include <sstream>

#include "trailscope/records/read_error.h"

namespace trailscope::records {
namespace {

TEST(KeyframesJsonlTest, ReadsAndRoundTrips) {
  std::istringstream in(
      R"({"id":3,"revision":2,"final":false,"seq":90,"t_ns":3000000000,)"
      R"("pose":{"t":[0,1,2],"q":[0,0,0,1],"s":1},"density":"semi_dense","points":12345,)"
      R"("coverage":0.125})"
      "\n"
      R"({"id":4,"revision":0,"final":true,"seq":120,"t_ns":4000000000,"pose":null,)"
      R"("density":"sparse","points":0,"coverage":0})"
      "\n");
  const auto keyframes = ParseKeyframesJsonl(in, "keyframes.jsonl");
  ASSERT_EQ(keyframes.size(), 2u);
  EXPECT_EQ(keyframes[0].id, 3);
  EXPECT_EQ(keyframes[0].revision, 2);
  EXPECT_FALSE(keyframes[0].final);
  EXPECT_EQ(keyframes[0].density, DepthDensity::kSemiDense);
  EXPECT_EQ(keyframes[0].points, 12345);
  EXPECT_EQ(keyframes[0].coverage, 0.125);
  EXPECT_EQ(keyframes[0].pose->t, Eigen::Vector3d(0, 1, 2));
  EXPECT_FALSE(keyframes[1].pose.has_value());

  std::ostringstream out;
  for (const auto& k : keyframes) WriteKeyframeRecord(out, k);
  std::istringstream again(out.str());
  const auto back = ParseKeyframesJsonl(again, "again");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].t_ns, 3000000000);
  EXPECT_EQ(back[0].pose->t, keyframes[0].pose->t);
  EXPECT_EQ(back[1].density, DepthDensity::kSparse);
  EXPECT_TRUE(back[1].final);
}

TEST(KeyframesJsonlTest, BadDensityNamesTheLine) {
  std::istringstream in(
      R"({"id":1,"revision":0,"final":true,"seq":1,"t_ns":1,"pose":null,"density":"thick",)"
      R"("points":0,"coverage":0})");
  try {
    ParseKeyframesJsonl(in, "kf.jsonl");
    FAIL();
  } catch (const ReadError& e) {
    EXPECT_EQ(std::string(e.what()),
              "kf.jsonl:1: 'density' must be \"dense\", \"semi_dense\" or \"sparse\"");
    EXPECT_EQ(e.line(), 1);
  }
}

}  // namespace
}  // namespace trailscope::records
