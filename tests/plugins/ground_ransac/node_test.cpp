// libtrailscope_ground_ransac.so through the node harness: its parameters, the keyframe queue (only
// the newest revision of a keyframe is segmented), the frame's own pose for re-projection (absent:
// nothing re-projected), and a flat ground seen by a level camera found where it is.
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <string>

namespace trailscope {
namespace {

using testing::NodeHarness;

constexpr int64_t kMs = 1000000;  // ns
constexpr int kW = 160, kH = 120;
constexpr double kHeight = 1.5;  // camera above the ground, map units

std::shared_ptr<const CameraModel> Camera() {
  auto c = std::make_shared<CameraModel>();
  c->width = kW, c->height = kH, c->fx = c->fy = 120, c->cx = 79.5, c->cy = 59.5;
  return c;
}

std::shared_ptr<Frame> MakeFrame(int64_t seq) {
  auto f = NodeHarness::Make<Frame>(seq, seq * 33 * kMs);
  f->bgr = cv::Mat(kH, kW, CV_8UC3, cv::Scalar(70, 90, 80));
  f->grey = cv::Mat(kH, kW, CV_8U, cv::Scalar(85));
  f->camera = Camera();
  return f;
}

// A level camera kHeight above flat ground (camera y down): the ray of row v meets the ground at
// depth kHeight * fy / (v - cy), so its inverse depth is (v - cy) / (kHeight * fy); rows at and
// above the horizon (v <= cy) see no ground and have no estimate.
std::shared_ptr<Keyframe> FlatGround(int64_t id, int revision, int64_t seq) {
  auto kf = NodeHarness::Make<Keyframe>(seq, seq * 33 * kMs);
  kf->id = id, kf->revision = revision, kf->final = false;
  kf->density = DepthDensity::kDense;
  kf->camera = Camera();
  kf->bgr = cv::Mat(kH, kW, CV_8UC3, cv::Scalar(70, 90, 80));
  kf->grey = cv::Mat(kH, kW, CV_8U, cv::Scalar(85));
  kf->idepth = cv::Mat(kH, kW, CV_32F, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  kf->idepth_var = cv::Mat(kH, kW, CV_32F, cv::Scalar(1e-4f));
  for (int v = 0; v < kH; ++v)
    if (v > kf->camera->cy + 2)
      kf->idepth.row(v).setTo(static_cast<float>((v - kf->camera->cy) / (kHeight * 120)));
  return kf;
}

std::shared_ptr<CameraPose> Pose(int64_t seq) {
  auto p = NodeHarness::Make<CameraPose>(seq, seq * 33 * kMs);
  p->tracking = TrackingState::kOk;
  return p;
}

NodeHarness Ground(const std::string& params = "") {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  h.SetGraphSeed(3);
  const Status st = h.Configure(params);
  EXPECT_TRUE(st.ok()) << st.message();
  return h;
}

TEST(GroundRansacNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  const Status st = h.Configure("segment_every_revisions: 0");
  EXPECT_NE(st.message().find("parameter 'segment_every_revisions' must be in [1, 1e+06], got 0"),
            std::string::npos)
      << st.message();
}

TEST(GroundRansacNode, AFlatGroundIsFoundLevelAndAtItsHeight) {
  auto h = Ground();
  ASSERT_TRUE(h.Push("keyframes", FlatGround(0, 0, 0)).ok());
  ASSERT_TRUE(h.Push("poses", Pose(0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  auto g = h.EmittedAs<GroundEstimate>("ground");
  ASSERT_EQ(g.size(), 1u);  // the keyframe's; none re-projected on the keyframe's own frame
  ASSERT_TRUE(g[0]->valid) << g[0]->reason;
  EXPECT_EQ(g[0]->keyframe_id, 0);
  EXPECT_NEAR(g[0]->plane.n.y(), -1.0, 1e-3);  // up is -y
  EXPECT_NEAR(g[0]->plane.d, kHeight, 1e-2);
  EXPECT_NEAR(g[0]->pitch_rad, 0.0, 1e-3);
  EXPECT_NEAR(g[0]->roll_rad, 0.0, 1e-3);
  EXPECT_NEAR(g[0]->horizon_row, 59.5, 0.5);
  EXPECT_EQ(h.EmittedAs<PointCloud>("clouds").size(), 1u);
}

TEST(GroundRansacNode, OnlyTheNewestQueuedRevisionOfAKeyframeIsSegmented) {
  auto h = Ground();
  ASSERT_TRUE(h.Push("keyframes", FlatGround(4, 0, 0)).ok());
  ASSERT_TRUE(h.Push("keyframes", FlatGround(4, 1, 0)).ok());
  ASSERT_TRUE(h.Push("poses", Pose(1)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(1)).ok());
  EXPECT_EQ(h.last_inputs().queue<Keyframe>("keyframes").size(), 2u);  // both handed over
  auto clouds = h.EmittedAs<PointCloud>("clouds");
  ASSERT_EQ(clouds.size(), 1u);
  EXPECT_EQ(clouds[0]->revision, 1);
}

TEST(GroundRansacNode, AFrameIsReprojectedOnlyWithItsOwnTrackedPose) {
  auto h = Ground();
  ASSERT_TRUE(h.Push("keyframes", FlatGround(0, 0, 0)).ok());
  ASSERT_TRUE(h.Push("poses", Pose(0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  h.ClearEmitted();
  ASSERT_TRUE(h.Push("frames", MakeFrame(1)).ok());  // no pose of frame 1 (frame 0's is not it)
  EXPECT_TRUE(h.emitted().empty());
  ASSERT_TRUE(h.Push("poses", Pose(2)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(2)).ok());
  auto g = h.EmittedAs<GroundEstimate>("ground");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0]->seq, 2);
  EXPECT_NEAR(g[0]->plane.d, kHeight, 1e-2);  // the same camera: the same plane
  auto m = h.EmittedAs<ObstacleMask>("obstacles");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(m[0]->reprojected);
  EXPECT_EQ(m[0]->data_seq, 0);
}

// Issue 17 item 2: a keyframe the node cannot use (here: no camera, then an inverse depth of
// another size than its camera) gets a ground estimate with valid: false and the reason, and the
// log says so once, for the first.
TEST(GroundRansacNode, AnUnusableKeyframeIsReportedInvalidWithTheReasonAndLoggedOnce) {
  auto h = Ground();
  auto no_camera = FlatGround(0, 0, 0);
  no_camera->camera.reset();
  ASSERT_TRUE(h.Push("keyframes", no_camera).ok());
  ASSERT_TRUE(h.Push("poses", Pose(0)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(0)).ok());
  auto wrong_size = FlatGround(1, 0, 1);
  cv::resize(wrong_size->idepth, wrong_size->idepth, cv::Size(kW / 2, kH / 2), 0, 0,
             cv::INTER_NEAREST);
  wrong_size->idepth_var.release();
  ASSERT_TRUE(h.Push("keyframes", wrong_size).ok());
  ASSERT_TRUE(h.Push("poses", Pose(1)).ok());
  ASSERT_TRUE(h.Push("frames", MakeFrame(1)).ok());

  auto g = h.EmittedAs<GroundEstimate>("ground");
  ASSERT_EQ(g.size(), 2u);
  EXPECT_FALSE(g[0]->valid);
  EXPECT_EQ(g[0]->keyframe_id, 0);
  EXPECT_EQ(g[0]->seq, 0);
  EXPECT_EQ(g[0]->reason, "keyframe 0 cannot be used: it has no camera (Keyframe::camera is null)");
  EXPECT_FALSE(g[1]->valid);
  EXPECT_EQ(g[1]->reason,
            "keyframe 1 cannot be used: KeyframeView: camera size differs from the inverse-depth "
            "size");
  EXPECT_TRUE(h.EmittedAs<PointCloud>("clouds").empty());
  int warnings = 0;
  for (const auto& line : h.logs())
    if (line.level == LogLevel::kWarning) {
      ++warnings;
      EXPECT_NE(line.message.find("keyframe 0 cannot be used: it has no camera"), std::string::npos)
          << line.message;
    }
  EXPECT_EQ(warnings, 1);
}

}  // namespace
}  // namespace trailscope
