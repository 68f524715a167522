// libtrailscope_validator.so through the node harness: its parameters, its optional inputs, the
// sync policy of each input, and one exact verdict.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "../detector_swarm/test_scenes.h"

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

// A 640x480 frame of detector_swarm's synthetic trail and the trail's cells on the 80x60 grid.
struct TrailFrame {
  std::shared_ptr<Frame> frame;
  cv::Mat cells;  // CV_8U 0/255, 80x60
};
TrailFrame SceneFrame(int64_t seq) {
  TrailFrame s;
  s.frame = NodeHarness::Make<Frame>(seq, seq * kMs);
  cv::Mat ribbon;
  s.frame->bgr = detector_swarm::testing::TrailScene(cv::Size(640, 480), 5, &ribbon, 0.0);
  cv::resize(ribbon, s.cells, cv::Size(80, 60), 0, 0, cv::INTER_AREA);
  s.cells = s.cells > 127;
  return s;
}

std::shared_ptr<TrailEstimate> FieldOf(const cv::Mat& cells, int64_t seq) {
  auto t = NodeHarness::Make<TrailEstimate>(seq, seq * kMs);
  cells.convertTo(t->field, CV_32F, 1.0 / 255.0);
  t->valid = true;
  return t;
}

std::shared_ptr<ObstacleMask> MaskOf(const cv::Mat& cells, int64_t seq) {
  auto m = NodeHarness::Make<ObstacleMask>(seq, seq * kMs);
  m->detector = cells.clone();
  m->data_seq = seq, m->data_t_ns = seq * kMs;
  return m;
}

// Six rows in fifteen of the trail marked as obstacles: more than a fifth of any region on it
// after the median, as a semi-dense map speckles the ground.
cv::Mat StripesOn(const cv::Mat& cells) {
  cv::Mat stripes = cv::Mat::zeros(cells.size(), CV_8U);
  for (int v = 0; v < cells.rows; ++v)
    if (v % 15 < 6) stripes.row(v).setTo(255);
  return stripes & cells;
}

Status PushFrame(NodeHarness& h, const TrailFrame& s, const std::shared_ptr<TrailEstimate>& trail,
                 const cv::Mat& obstacles) {
  Status st = h.Push("frames", s.frame);
  if (st.ok()) st = h.Push("obstacles", MaskOf(obstacles, s.frame->seq));
  if (st.ok()) st = h.Push("trail", trail);
  return st;
}

TEST(ValidatorNode, ObstaclesTheTrailItselfShowsDoNotCompromiseAHypothesisOnIt) {
  // The hypothesis is the trail; over a quarter of it is on obstacles, as much as of the appearance
  // check's own trail region. The paper's test alone says compromised; the relative one ok.
  const TrailFrame s = SceneFrame(0);
  const cv::Mat stripes = StripesOn(s.cells);
  auto paper = Validator("max_mask_age_ms: 0\nappearance_relative_obstacles: false");
  auto relative = Validator("max_mask_age_ms: 0");
  ASSERT_TRUE(PushFrame(paper, s, FieldOf(s.cells, 0), stripes).ok());
  ASSERT_TRUE(PushFrame(relative, s, FieldOf(s.cells, 0), stripes).ok());
  const auto p = paper.EmittedAs<Validation>("validation");
  const auto r = relative.EmittedAs<Validation>("validation");
  ASSERT_EQ(p.size(), 1u);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_GT(p[0]->conflict_fraction, 0.25);
  EXPECT_EQ(p[0]->status, ValidationStatus::kCompromised);
  EXPECT_DOUBLE_EQ(r[0]->conflict_fraction, p[0]->conflict_fraction);  // reported as measured
  EXPECT_EQ(r[0]->status, ValidationStatus::kOk);
}

TEST(ValidatorNode, AHypothesisOnAnObstacleOnTheTrailStaysCompromised) {
  // A blob on the trail's near part that an obstacle covers whole, the rest of the trail clear:
  // the check agrees (the blob lies inside its wedge) and its own region is mostly clear, so the
  // conflict beyond it is far above the limit.
  const TrailFrame s = SceneFrame(0);
  cv::Mat blob = cv::Mat::zeros(s.cells.size(), CV_8U);
  blob(cv::Rect(36, 44, 8, 10)).setTo(255);
  blob &= s.cells;
  ASSERT_GT(cv::countNonZero(blob), 60);
  auto h = Validator("max_mask_age_ms: 0");
  ASSERT_TRUE(PushFrame(h, s, FieldOf(blob, 0), blob).ok());
  const auto v = h.EmittedAs<Validation>("validation");
  ASSERT_EQ(v.size(), 1u);
  EXPECT_DOUBLE_EQ(v[0]->conflict_fraction, 1.0);
  EXPECT_EQ(v[0]->status, ValidationStatus::kCompromised);
}

}  // namespace
}  // namespace trailscope
