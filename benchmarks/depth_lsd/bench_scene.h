// Shared setup of the depth_lsd benchmarks: a 640x480 corridor keyframe with exact depth on its
// high-gradient pixels and a second view a few centimetres ahead.
#pragma once

#include <memory>

#include "planes_scene.h"
#include "synthetic_sequence.h"
#include "trailscope/depth_lsd/depth_map.h"
#include "trailscope/depth_lsd/image_pyramid.h"
#include "trailscope/depth_lsd/tracking_reference.h"

namespace trailscope::depth_lsd::bench {

struct Scene {
  ts::PinholeK k;
  PinholeCamera K;
  LsdOptions o;
  Eigen::Isometry3d T0, T1;
  ts::RenderedView v0, v1;
  ImagePyramid p0, p1;
  cv::Mat gt0;
  DepthMap exact;  // exact inverse depth on the candidates, σ² = 1e-3 (a converged keyframe)
  std::shared_ptr<const TrackingReference> ref;
};

inline const Scene& GetScene() {
  static std::unique_ptr<Scene> s;
  if (s) return *s;
  s = std::make_unique<Scene>();
  s->k = testing::MakeK(640, 480);
  s->K = testing::ToIntrinsics(s->k);
  const auto rects = ts::make_corridor_scene(5, 1024);
  s->T0 = testing::Pose({0, 0, 0}, 0);
  s->T1 = testing::Pose({0.02, -0.005, 0.04}, 0.004);
  s->v0 = ts::render_rects(rects, s->k, s->T0);
  s->v1 = ts::render_rects(rects, s->k, s->T1);
  s->p0 = BuildPyramid(s->v0.grey, s->K);
  s->p1 = BuildPyramid(s->v1.grey, s->K);
  s->gt0 = testing::InverseDepth(s->v0.depth);
  DepthMap cand(s->K, s->o);
  cand.SetKeyframeImage(s->p0);
  cv::Mat id(s->gt0.size(), CV_32F, cv::Scalar(NAN));
  for (int idx : cand.candidates()) id.ptr<float>()[idx] = s->gt0.ptr<float>()[idx];
  s->exact = DepthMap::FromImages(s->K, s->o, id, cv::Mat(id.size(), CV_32F, cv::Scalar(1e-3f)));
  s->exact.SetKeyframeImage(s->p0);
  s->ref = BuildTrackingReference(0, s->K, s->p0, s->exact, 1);
  return *s;
}

}  // namespace trailscope::depth_lsd::bench
