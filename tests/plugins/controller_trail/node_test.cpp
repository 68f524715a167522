// libtrailscope_controller_trail.so through the node harness: its parameters, its optional inputs,
// the sync policy of each input, and exact commands.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <string>

namespace trailscope {
namespace {

using testing::NodeHarness;

constexpr int64_t kMs = 1000000;  // ns

std::shared_ptr<Frame> MakeFrame(int64_t seq) {
  auto f = NodeHarness::Make<Frame>(seq, seq * 33 * kMs);
  f->bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0));
  auto cam = std::make_shared<CameraModel>();
  cam->width = 320, cam->height = 240, cam->fx = cam->fy = 250, cam->cx = 159.5, cam->cy = 119.5;
  f->camera = cam;
  return f;
}

// A valid estimate straight ahead (on the principal point's column), pointing 0.5 rad right.
std::shared_ptr<TrailEstimate> MakeTrail(int64_t seq) {
  auto t = NodeHarness::Make<TrailEstimate>(seq, seq * 33 * kMs);
  t->valid = true;
  t->image_size = cv::Size(320, 240);
  t->centroid = {159.5, 180};
  t->direction_rad = 0.5;
  return t;
}

std::shared_ptr<Validation> MakeVerdict(int64_t seq, ValidationStatus status) {
  auto v = NodeHarness::Make<Validation>(seq, seq * 33 * kMs);
  v->status = status;
  return v;
}

NodeHarness Controller(const std::string& params = "") {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure(params);
  EXPECT_TRUE(st.ok()) << st.message();
  return h;
}

TEST(ControllerTrailNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("cruise_speed_mps: 30");
  EXPECT_NE(st.message().find("parameter 'cruise_speed_mps' must be in [0, 20], got 30"),
            std::string::npos)
      << st.message();
}

TEST(ControllerTrailNode, WithoutATrailItCreepsOnHoldingItsHeading) {
  auto h = Controller();
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  auto c = h.EmittedAs<DroneCommand>("commands");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0]->mode, "no_trail");
  EXPECT_EQ(c[0]->forward_mps, 0.6);
  EXPECT_EQ(c[0]->yaw_rate_rps, 0);
  EXPECT_EQ(c[0]->seq, 0);
}

TEST(ControllerTrailNode, ATrailStraightAheadTurnsByItsDirectionAlone) {
  // Bearing 0 (the centroid is on the principal column), so yaw = -direction_gain * 0.5.
  auto h = Controller();
  ASSERT_TRUE(h.Push("trail", MakeTrail(0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  auto c = h.EmittedAs<DroneCommand>("commands");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0]->mode, "trail");
  EXPECT_DOUBLE_EQ(c[0]->yaw_rate_rps, -0.3);
  EXPECT_DOUBLE_EQ(c[0]->lateral_mps, 0);
  EXPECT_DOUBLE_EQ(c[0]->forward_mps, 2.0);
}

TEST(ControllerTrailNode, TrailAndVerdictAreTakenOnlyForTheirOwnFrame) {
  auto h = Controller();
  ASSERT_TRUE(h.Push("trail", MakeTrail(0)).ok());
  ASSERT_TRUE(h.Push("validation", MakeVerdict(0, ValidationStatus::kCompromised)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(1)).ok());  // exact: frame 0's packets are not frame 1's
  auto c = h.EmittedAs<DroneCommand>("commands");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0]->mode, "compromised");
  EXPECT_DOUBLE_EQ(c[0]->forward_mps, 1.0);  // cruise x compromised_factor
  EXPECT_EQ(c[1]->mode, "no_trail");
}

TEST(ControllerTrailNode, TheGroundPlaneIsHeldUntilItsMaxAge) {
  auto h = Controller();
  auto g = NodeHarness::Make<GroundEstimate>(0, 0);
  g->valid = true;
  ASSERT_TRUE(h.Push("ground", g).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(60)).ok());  // 1980 ms later
  EXPECT_EQ(h.last_inputs().get("ground"), g);
  ASSERT_TRUE(h.Push("frames", MakeFrame(61)).ok());  // 2013 ms: older than max_age_ms 2000
  EXPECT_TRUE(h.last_inputs().stale("ground"));
  EXPECT_EQ(h.last_inputs().get("ground"), nullptr);
}

TEST(ControllerTrailNode, StraightIgnoresTheTrail) {
  auto h = Controller("straight: true");
  ASSERT_TRUE(h.Push("trail", MakeTrail(0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  auto c = h.EmittedAs<DroneCommand>("commands");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0]->mode, "straight");
  EXPECT_EQ(c[0]->yaw_rate_rps, 0);
}

}  // namespace
}  // namespace trailscope
