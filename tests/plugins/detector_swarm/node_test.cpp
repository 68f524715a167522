// libtrailscope_detector_swarm.so through the node harness: its parameters, the optional inputs
// (obstacles and ground held by latest_before until their max age, poses taken for the trigger's
// frame), and one exact estimate.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <opencv2/imgproc.hpp>
#include <string>

namespace trailscope {
namespace {

using testing::NodeHarness;

constexpr int64_t kMs = 1000000;  // ns

std::shared_ptr<Frame> Grey(int64_t seq, int64_t t_ns) {
  auto f = NodeHarness::Make<Frame>(seq, t_ns);
  f->bgr = cv::Mat(120, 160, CV_8UC3, cv::Scalar(90, 110, 100));
  cv::cvtColor(f->bgr, f->grey, cv::COLOR_BGR2GRAY);
  return f;
}

// Obstacles on the left half of the 80x60 detector grid.
std::shared_ptr<ObstacleMask> Mask(int64_t seq, int64_t t_ns) {
  auto m = NodeHarness::Make<ObstacleMask>(seq, t_ns);
  m->detector = cv::Mat::zeros(60, 80, CV_8U);
  m->detector.colRange(0, 40).setTo(255);
  m->full = cv::Mat::zeros(120, 160, CV_8U);
  m->full.colRange(0, 80).setTo(255);
  m->data_seq = seq, m->data_t_ns = t_ns;
  return m;
}

NodeHarness Detector(const std::string& params = "") {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  h.SetGraphSeed(7);
  const Status st = h.Configure(params);
  EXPECT_TRUE(st.ok()) << st.message();
  return h;
}

TEST(DetectorSwarmNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("model: fancy");
  EXPECT_NE(st.message().find("parameter 'model' "), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("fancy"), std::string::npos) << st.message();
}

TEST(DetectorSwarmNode, AUniformImageHasNoTrail) {
  auto h = Detector();
  ASSERT_TRUE(h.Push("frames", Grey(3, 100 * kMs)).ok());
  auto t = h.EmittedAs<TrailEstimate>("trail");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0]->seq, 3);
  EXPECT_EQ(t[0]->t_ns, 100 * kMs);
  EXPECT_FALSE(t[0]->valid);
  EXPECT_EQ(t[0]->image_size, cv::Size(160, 120));
  ASSERT_EQ(t[0]->field.size(), cv::Size(80, 60));
  EXPECT_EQ(cv::countNonZero(t[0]->field), 0);
  EXPECT_EQ(cv::countNonZero(t[0]->region), 0);
  EXPECT_EQ(t[0]->area_px, 0);
  EXPECT_FALSE(t[0]->used_3d);  // no obstacles connected: the original 2-D detector
}

TEST(DetectorSwarmNode, ObstaclesAreUsedUntilTheirMaxAgeAndOnlyWith3d) {
  auto h = Detector();
  ASSERT_TRUE(h.Push("obstacles", Mask(0, 0)).ok());
  ASSERT_TRUE(h.Push("frames", Grey(30, 1000 * kMs)).ok());  // 1 s old: used
  ASSERT_TRUE(h.Push("frames", Grey(75, 2500 * kMs)).ok());  // 2.5 s old: stale, max_age_ms 2000
  auto t = h.EmittedAs<TrailEstimate>("trail");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_TRUE(t[0]->used_3d);
  ASSERT_EQ(t[0]->used_obstacles.size(), cv::Size(80, 60));
  EXPECT_EQ(t[0]->used_obstacles.at<uint8_t>(30, 10), 255);
  EXPECT_EQ(t[0]->used_obstacles.at<uint8_t>(30, 70), 0);
  EXPECT_FALSE(t[1]->used_3d);
  EXPECT_TRUE(h.last_inputs().stale("obstacles"));

  auto flat = Detector("use_3d: false");
  ASSERT_TRUE(flat.Push("obstacles", Mask(0, 0)).ok());
  ASSERT_TRUE(flat.Push("frames", Grey(30, 1000 * kMs)).ok());
  EXPECT_FALSE(flat.EmittedAs<TrailEstimate>("trail")[0]->used_3d);
}

// Obstacles on the right half: told apart from Mask() in what the detector used.
std::shared_ptr<ObstacleMask> RightMask(int64_t seq, int64_t t_ns, int64_t data_seq) {
  auto m = Mask(seq, t_ns);
  m->detector = cv::Mat::zeros(60, 80, CV_8U);
  m->detector.colRange(40, 80).setTo(255);
  m->full = cv::Mat::zeros(120, 160, CV_8U);
  m->full.colRange(80, 160).setTo(255);
  m->data_seq = data_seq;
  return m;
}

// frames.jsonl's trail.obstacles_seq comes from TrailEstimate::obstacles_data_seq: the data_seq of
// the mask this estimate was made with (the newest before the frame, here a reprojected one whose
// keyframe is older than its own seq), -1 with none, stale or unused; for both models.
TEST(DetectorSwarmNode, TheEstimateNamesTheObstacleMaskItUsed) {
  for (const char* model : {"model: wedge", "model: paper"}) {
    SCOPED_TRACE(model);
    auto h = Detector(model);
    ASSERT_TRUE(h.Push("frames", Grey(0, 0)).ok());  // no mask yet
    ASSERT_TRUE(h.Push("obstacles", Mask(2, 40 * kMs)).ok());
    ASSERT_TRUE(h.Push("frames", Grey(3, 60 * kMs)).ok());
    ASSERT_TRUE(h.Push("obstacles", RightMask(5, 100 * kMs, 2)).ok());  // keyframe 2, carried
    ASSERT_TRUE(h.Push("obstacles", RightMask(8, 160 * kMs, 7)).ok());
    ASSERT_TRUE(h.Push("frames", Grey(8, 160 * kMs)).ok());
    ASSERT_TRUE(h.Push("frames", Grey(200, 4000 * kMs)).ok());  // 3.8 s on: stale
    const auto t = h.EmittedAs<TrailEstimate>("trail");
    ASSERT_EQ(t.size(), 4u);
    EXPECT_EQ(t[0]->obstacles_data_seq, -1);
    EXPECT_EQ(t[1]->obstacles_data_seq, 2);
    EXPECT_EQ(t[2]->obstacles_data_seq, 7);
    EXPECT_EQ(t[3]->obstacles_data_seq, -1);
    // The mask named is the one whose obstacles the estimate shows.
    ASSERT_EQ(t[1]->used_obstacles.size(), cv::Size(80, 60));
    ASSERT_EQ(t[2]->used_obstacles.size(), cv::Size(80, 60));
    EXPECT_EQ(t[1]->used_obstacles.at<uint8_t>(30, 10), 255);
    EXPECT_EQ(t[1]->used_obstacles.at<uint8_t>(30, 70), 0);
    EXPECT_EQ(t[2]->used_obstacles.at<uint8_t>(30, 10), 0);
    EXPECT_EQ(t[2]->used_obstacles.at<uint8_t>(30, 70), 255);
  }
  auto flat = Detector("use_3d: false");
  ASSERT_TRUE(flat.Push("obstacles", Mask(0, 0)).ok());
  ASSERT_TRUE(flat.Push("frames", Grey(1, 20 * kMs)).ok());
  EXPECT_EQ(flat.EmittedAs<TrailEstimate>("trail")[0]->obstacles_data_seq, -1);
}

TEST(DetectorSwarmNode, KeyframeTriggeringNeedsThePosesOfTheSameFrame) {
  auto h = Detector("trigger: keyframes");
  EXPECT_EQ(h.Push("frames", Grey(0, 0)).message(),
            "trigger: keyframes needs the 'poses' input connected to a depth source");
  auto pose = NodeHarness::Make<CameraPose>(1, 33 * kMs);
  pose->keyframe = true;
  ASSERT_TRUE(h.Push("poses", pose).ok());
  ASSERT_TRUE(h.Push("frames", Grey(1, 33 * kMs)).ok());  // a keyframe: runs
  auto other = NodeHarness::Make<CameraPose>(2, 66 * kMs);
  ASSERT_TRUE(h.Push("poses", other).ok());
  ASSERT_TRUE(h.Push("frames", Grey(2, 66 * kMs)).ok());  // not a keyframe: nothing
  auto t = h.EmittedAs<TrailEstimate>("trail");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0]->seq, 1);
}

TEST(DetectorSwarmNode, ThePaperModelRunsWithItsSeed) {
  auto a = Detector("model: paper");
  auto b = Detector("model: paper");
  ASSERT_TRUE(a.Push("frames", Grey(0, 0)).ok());
  ASSERT_TRUE(b.Push("frames", Grey(0, 0)).ok());
  auto ta = a.EmittedAs<TrailEstimate>("trail"), tb = b.EmittedAs<TrailEstimate>("trail");
  ASSERT_EQ(ta.size(), 1u);
  ASSERT_EQ(tb.size(), 1u);
  EXPECT_EQ(cv::norm(ta[0]->field, tb[0]->field, cv::NORM_INF), 0);  // same graph seed, same field
  EXPECT_TRUE(ta[0]->learning);  // the paper's learning phase starts with the first frame
}

}  // namespace
}  // namespace trailscope
