// libtrailscope_validator.so through the node harness: its parameters, its optional inputs, the
// sync policy of each input, and one exact verdict.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <cmath>
#include <string>

namespace trailscope {
namespace {

using testing::NodeHarness;

constexpr int64_t kMs = 1000000;  // ns

// A neural field whose trail is the columns [30, 50) of the 80x60 grid.
std::shared_ptr<TrailEstimate> Trail(int64_t seq, int64_t t_ns) {
  auto t = NodeHarness::Make<TrailEstimate>(seq, t_ns);
  t->field = cv::Mat::zeros(60, 80, CV_32F);
  t->field.colRange(30, 50).setTo(1.0f);
  t->valid = true;
  return t;
}

// Obstacles on the columns [40, 60): half of the trail above.
std::shared_ptr<ObstacleMask> Mask(int64_t seq, int64_t t_ns) {
  auto m = NodeHarness::Make<ObstacleMask>(seq, t_ns);
  m->detector = cv::Mat::zeros(60, 80, CV_8U);
  m->detector.colRange(40, 60).setTo(255);
  m->data_seq = seq, m->data_t_ns = t_ns;
  return m;
}

NodeHarness Validator(const std::string& params) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure(params);
  EXPECT_TRUE(st.ok()) << st.message();
  return h;
}

TEST(ValidatorNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("nu: 2");
  EXPECT_NE(st.message().find("parameter 'nu' must be in [0, 1], got 2"), std::string::npos)
      << st.message();
}

TEST(ValidatorNode, ACoresRefusalNamesTheGraphKeyAndValue) {
  // In the contract's range but refused by the core's own rule, which names its own field: the
  // message leads with the graph's key (OptionBinder::IsValid).
  auto even = NodeHarness::FromPlugin(PLUGIN_FILE);
  EXPECT_EQ(even.Configure("median: 4").message(),
            "configure failed: parameter 'median' = 4: median_kernel must be odd >= 1");
  auto one = NodeHarness::FromPlugin(PLUGIN_FILE);
  EXPECT_EQ(one.Configure("nu: 1").message(),
            "configure failed: parameter 'nu' = 1: trail_fraction_of_max must be in [0, 1)");
}

TEST(ValidatorNode, WithoutTheOptionalInputsItSaysNo3d) {
  auto h = Validator("");
  ASSERT_TRUE(h.Push("trail", Trail(0, 0)).ok());
  auto v = h.EmittedAs<Validation>("validation");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0]->status, ValidationStatus::kNo3d);
  EXPECT_EQ(v[0]->seq, 0);
}

TEST(ValidatorNode, HalfTheTrailOnObstaclesIsCompromisedWithAnExactConfidence) {
  // No age fall-off: the confidence is the conflict term alone, 2^(-0.5 / 0.2).
  auto h = Validator("max_mask_age_ms: 0\nappearance_check: false");
  ASSERT_TRUE(h.Push("obstacles", Mask(0, 0)).ok());
  ASSERT_TRUE(h.Push("trail", Trail(0, 0)).ok());
  auto v = h.EmittedAs<Validation>("validation");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0]->status, ValidationStatus::kCompromised);
  EXPECT_DOUBLE_EQ(v[0]->conflict_fraction, 0.5);  // 600 of 1200 trail cells
  EXPECT_DOUBLE_EQ(v[0]->confidence, std::pow(2.0, -2.5));
  ASSERT_EQ(v[0]->conflicts.size(), 1u);
  EXPECT_EQ(v[0]->conflicts[0], cv::Rect(40, 0, 10, 60));
  EXPECT_EQ(v[0]->grid_size, cv::Size(80, 60));
}

TEST(ValidatorNode, ObstaclesAreHeldUntilTheContractsMaxAge) {
  auto h = Validator("appearance_check: false");
  ASSERT_TRUE(h.Push("obstacles", Mask(0, 0)).ok());
  ASSERT_TRUE(h.Push("trail", Trail(30, 1000 * kMs)).ok());  // 1 s later: held
  EXPECT_DOUBLE_EQ(h.last_inputs().age_ms("obstacles"), 1000);
  ASSERT_TRUE(h.Push("trail", Trail(75, 2500 * kMs)).ok());  // 2.5 s: stale (max_age_ms 2000)
  EXPECT_TRUE(h.last_inputs().stale("obstacles"));
  auto v = h.EmittedAs<Validation>("validation");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0]->status, ValidationStatus::kCompromised);
  EXPECT_EQ(v[1]->status, ValidationStatus::kNo3d);
  // A mask from after the trail's frame is not used for it (latest_before, not latest).
  ASSERT_TRUE(h.Push("obstacles", Mask(80, 2700 * kMs)).ok());
  ASSERT_TRUE(h.Push("trail", Trail(76, 2533 * kMs)).ok());
  EXPECT_EQ(h.EmittedAs<Validation>("validation")[2]->status, ValidationStatus::kNo3d);
}

TEST(ValidatorNode, FramesAndGroundFollowTheirPolicies) {
  auto h = Validator("");
  auto frame = NodeHarness::Make<Frame>(4, 4 * kMs);
  frame->bgr = cv::Mat(60, 80, CV_8UC3, cv::Scalar(90, 120, 100));
  auto ground = NodeHarness::Make<GroundEstimate>(1, 1 * kMs);
  ground->valid = true, ground->horizon_row = 10;
  ASSERT_TRUE(h.Push("frames", frame).ok());
  ASSERT_TRUE(h.Push("ground", ground).ok());
  ASSERT_TRUE(h.Push("trail", Trail(5, 5 * kMs)).ok());
  EXPECT_EQ(h.last_inputs().get("frames"), nullptr);  // exact: frame 4 is not frame 5's
  EXPECT_DOUBLE_EQ(h.last_inputs().age_ms("ground"), 4);
  ASSERT_TRUE(h.Push("trail", Trail(4, 4 * kMs)).ok());
  EXPECT_EQ(h.last_inputs().get("frames"), frame);
  EXPECT_EQ(h.EmittedAs<Validation>("validation").size(), 2u);
}

}  // namespace
}  // namespace trailscope
