// libtrailscope_depth_sfm.so through the node harness, as a depth source's role asks: its
// parameters, the camera it needs, a frame it cannot use, and a pose for every frame, stamped with
// that frame (its only input is its trigger: no optional inputs).
#include <gtest/gtest.h>
#include <trailscope/packets.h>
#include <trailscope/testing/node_harness.h>

#include <map>
#include <opencv2/core.hpp>
#include <string>

#include "synthetic_flight.h"

namespace trailscope {
namespace {

using testing::NodeHarness;

constexpr int64_t kMs = 1000000;  // ns

std::shared_ptr<const CameraModel> Camera(int w, int h) {
  auto c = std::make_shared<CameraModel>();
  c->width = w, c->height = h, c->fx = c->fy = 0.8 * w, c->cx = 0.5 * w - 0.5,
  c->cy = 0.5 * h - 0.5;
  c->source = "test";
  return c;
}

// Texture (a fixed pseudo-random pattern) shifted one pixel right per frame.
std::shared_ptr<Frame> Textured(int64_t seq, int w = 160, int h = 120) {
  cv::Mat pattern(h, w + 16, CV_8U);
  cv::RNG rng(12345);
  rng.fill(pattern, cv::RNG::UNIFORM, 0, 255);
  auto f = NodeHarness::Make<Frame>(seq, seq * 33 * kMs);
  f->grey = pattern.colRange(16 - static_cast<int>(seq), 16 - static_cast<int>(seq) + w).clone();
  cv::Mat channels[] = {f->grey, f->grey, f->grey};
  cv::merge(channels, 3, f->bgr);
  f->camera = Camera(w, h);
  return f;
}

NodeHarness Source(const std::string& params = "") {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  h.SetCamera(Camera(160, 120));
  h.SetGraphSeed(5);
  const Status st = h.Configure(params);
  EXPECT_TRUE(st.ok()) << st.message();
  return h;
}

TEST(DepthSfmNode, ABadParameterIsRejectedWithItsName) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  h.SetCamera(Camera(160, 120));
  const Status st = h.Configure("max_features: 5");
  EXPECT_NE(st.message().find("parameter 'max_features' must be in [10, 100000], got 5"),
            std::string::npos)
      << st.message();
}

TEST(DepthSfmNode, WithoutACameraItSaysWhereToGiveOne) {
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  EXPECT_EQ(
      h.Configure().message(),
      "configure failed: depth_sfm needs a camera: pass --camera, set camera: in the graph, or "
      "put camera.yaml in the input folder");
}

TEST(DepthSfmNode, AFrameWithoutACameraIsAnErrorNamingIt) {
  auto h = Source();
  auto f = Textured(0);
  f->camera = nullptr;
  EXPECT_EQ(h.Push("frames", f).message(), "frame 0 carries no camera");
}

TEST(DepthSfmNode, EveryFrameGetsAPoseStampedWithIt) {
  auto h = Source();
  for (int64_t k = 0; k < 4; ++k) ASSERT_TRUE(h.Push("frames", Textured(k)).ok());
  ASSERT_TRUE(h.Finish().ok());
  auto poses = h.EmittedAs<CameraPose>("poses");
  ASSERT_EQ(poses.size(), 4u);
  for (int64_t k = 0; k < 4; ++k) {
    EXPECT_EQ(poses[k]->seq, k);
    EXPECT_EQ(poses[k]->t_ns, k * 33 * kMs);
  }
  for (const auto& kf : h.EmittedAs<Keyframe>("keyframes")) {  // whatever it made: well formed
    EXPECT_GE(kf->id, 0);
    ASSERT_NE(kf->camera, nullptr);
    EXPECT_EQ(kf->idepth.size(), kf->idepth_var.size());
  }
}

// --realtime: bundle adjustment on the core's mapping thread. A keyframe's revisions come out in
// later calls, in order, each keyframe ends final, and a keyframe frame's colour still rides on
// its first revision (the node keeps it until then).
TEST(DepthSfmNode, RealtimeKeyframesComeLaterInOrderWithTheirColour) {
  constexpr int kFrames = 60;
  const auto grey = depth_sfm::testing::RenderFlightGrey(depth_sfm::testing::CorridorFlight(150));
  const auto k = depth_sfm::testing::Pinhole();
  auto cam = std::make_shared<CameraModel>(*Camera(k.width, k.height));
  cam->fx = k.fx, cam->fy = k.fy, cam->cx = k.cx, cam->cy = k.cy;
  auto h = NodeHarness::FromPlugin(PLUGIN_FILE);
  h.SetCamera(cam);
  h.SetRealtime(true);
  ASSERT_TRUE(h.Configure().ok());
  for (int64_t i = 0; i < kFrames; ++i) {
    auto f = NodeHarness::Make<Frame>(i, i * 20 * kMs);
    f->grey = grey[i];
    cv::Mat channels[] = {f->grey, f->grey, f->grey};
    cv::merge(channels, 3, f->bgr);
    f->camera = cam;
    ASSERT_TRUE(h.Push("frames", f).ok()) << "frame " << i;
  }
  ASSERT_TRUE(h.Finish().ok());
  const auto poses = h.EmittedAs<CameraPose>("poses");
  ASSERT_EQ(poses.size(), static_cast<size_t>(kFrames));
  std::map<int64_t, int> revision;
  std::map<int64_t, bool> final;
  std::map<int64_t, bool> coloured_first;  // by seq
  for (const auto& kf : h.EmittedAs<Keyframe>("keyframes")) {
    auto it = revision.find(kf->id);
    EXPECT_EQ(kf->revision, it == revision.end() ? 0 : it->second + 1) << "keyframe " << kf->id;
    EXPECT_FALSE(final[kf->id]) << "after final, keyframe " << kf->id;
    revision[kf->id] = kf->revision, final[kf->id] = kf->final;
    if (kf->revision == 0) coloured_first[kf->seq] = !kf->bgr.empty();
  }
  for (const auto& [id, f] : final) EXPECT_TRUE(f) << "keyframe " << id << " never final";
  int made = 0;
  for (const auto& p : poses) {
    if (!p->keyframe) continue;
    ++made;
    ASSERT_TRUE(coloured_first.count(p->seq)) << "no keyframe from frame " << p->seq;
    EXPECT_TRUE(coloured_first[p->seq]) << "keyframe of frame " << p->seq << " without colour";
  }
  EXPECT_GE(made, 3);
  bool logged = false;
  for (const auto& l : h.logs()) logged |= l.message.find("mapping thread:") != std::string::npos;
  EXPECT_TRUE(logged);
}

}  // namespace
}  // namespace trailscope
