#include "trailscope/depth_lsd/direct_alignment.h"

#include <gtest/gtest.h>

#include "synthetic_sequence.h"

namespace trailscope::depth_lsd {
namespace {

using testing::MakeK;
using testing::Pose;
using testing::ToIntrinsics;

// Reference from exact depth on the keyframe's high-gradient pixels.
std::shared_ptr<const TrackingReference> ExactReference(const ts::RenderedView& view,
                                                        const PinholeCamera& K, const LsdOptions& o,
                                                        const ImagePyramid& pyr,
                                                        double idepth_scale) {
  cv::Mat id = testing::InverseDepth(view.depth) * idepth_scale;
  cv::Mat var(id.size(), CV_32F, cv::Scalar(1e-4f * idepth_scale * idepth_scale));
  const float g2 = static_cast<float>(o.stereo.min_use_grad * o.stereo.min_use_grad);
  for (int y = 0; y < id.rows; ++y)
    for (int x = 0; x < id.cols; ++x)
      if (pyr.igg[0].at<cv::Vec4f>(y, x)[3] < g2) id.at<float>(y, x) = NAN;
  const DepthMap dm = DepthMap::FromImages(K, o, id, var);
  return BuildTrackingReference(0, K, pyr, dm, 1);
}

TEST(DirectAlignmentTest, SE3RecoversKnownSmallMotionFromExactDepth) {
  const auto scene = ts::make_corridor_scene(11);
  const auto k = MakeK(640, 480);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto T0 = Pose({0, 0, 0}, 0);
  const auto T1 = Pose({0.08, -0.03, 0.15}, 0.02, -0.01, 0.005);
  const auto v0 = ts::render_rects(scene, k, T0), v1 = ts::render_rects(scene, k, T1);
  const ImagePyramid p0 = BuildPyramid(v0.grey, K), p1 = BuildPyramid(v1.grey, K);
  const auto ref = ExactReference(v0, K, o, p0, 1.0);
  const SE3AlignmentResult r = AlignSE3(*ref, p1, SE3(), o.tracker, o.stereo.camera_pixel_noise);
  ASSERT_TRUE(r.good) << r.reason;
  const SE3 truth = testing::Relative(T1, T0);
  const SE3 err = r.T_frame_ref * truth.Inverse();
  // Scene depth 3–8 m: 1% of depth is ≥ 3 cm; the exact case should do far better.
  std::printf("translation error %.5f m, rotation error %.5f deg, good ratio %.3f\n",
              err.translation().norm(), So3Log(err.quaternion()).norm() * 180 / M_PI,
              r.stats.good_ratio());
  EXPECT_LT(err.translation().norm(), 0.01 * 3.0);
  EXPECT_LT(So3Log(err.quaternion()).norm() * 180 / M_PI, 0.1);
  EXPECT_GT(r.stats.good_ratio(), 0.8);
  EXPECT_GT(r.stats.usage(), 0.8);
}

TEST(DirectAlignmentTest, SE3FailsOnUnrelatedImage) {
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto v0 = ts::render_rects(ts::make_corridor_scene(11), k, Pose({0, 0, 0}, 0));
  const auto v1 = ts::render_rects(ts::make_corridor_scene(99), k, Pose({0, 0, 0}, 0));
  const ImagePyramid p0 = BuildPyramid(v0.grey, K), p1 = BuildPyramid(v1.grey, K);
  const auto ref = ExactReference(v0, K, o, p0, 1.0);
  const SE3AlignmentResult r = AlignSE3(*ref, p1, SE3(), o.tracker, o.stereo.camera_pixel_noise);
  EXPECT_FALSE(r.good);
  EXPECT_FALSE(r.reason.empty());
}

TEST(DirectAlignmentTest, Sim3RecoversScaleBetweenKeyframes) {
  const auto scene = ts::make_corridor_scene(12);
  const auto k = MakeK(320, 240);
  const PinholeCamera K = ToIntrinsics(k);
  const LsdOptions o;
  const auto T0 = Pose({0, 0, 0}, 0), T1 = Pose({0.05, 0.02, 0.2}, -0.02);
  const auto v0 = ts::render_rects(scene, k, T0), v1 = ts::render_rects(scene, k, T1);
  const ImagePyramid p0 = BuildPyramid(v0.grey, K), p1 = BuildPyramid(v1.grey, K);
  // Keyframe 1's units are half a metre (idepth halved, coordinates doubled): S_0_1 has scale 0.5.
  const auto r0 = ExactReference(v0, K, o, p0, 1.0);
  const auto r1 = ExactReference(v1, K, o, p1, 0.5);
  const SE3 T01 = testing::Relative(T0, T1);  // maps camera-1 metric points into camera 0
  const Sim3 truth(T01.quaternion(), T01.translation(), 0.5);
  const Sim3 init(T01.quaternion(), T01.translation() + Vec3(0.02, -0.01, 0.03), 0.6);
  const Sim3AlignmentResult r =
      AlignSim3(*r1, *r0, init, o.tracker, o.graph, o.stereo.camera_pixel_noise);
  ASSERT_TRUE(r.good) << r.reason << " good ratio " << r.stats.good_ratio() << " used "
                      << r.stats.used;
  EXPECT_NEAR(r.S_target_source.scale(), 0.5, 0.005);
  EXPECT_LT((r.S_target_source.translation() - truth.translation()).norm(), 0.01);
  EXPECT_GT(r.depth_residuals, 100);
}

}  // namespace
}  // namespace trailscope::depth_lsd
