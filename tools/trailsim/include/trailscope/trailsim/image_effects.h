// Camera effects applied to a rendered frame (never to its ground truth): exposure changes, motion
// blur, sensor noise, JPEG compression — in that order, as in a camera.
#pragma once

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>

#include "trailscope/trailsim/renderer.h"

namespace trailscope::trailsim {

// Applies world.params.effects to `bgr` of frame `frame.index` in place. Deterministic: the noise
// of frame i comes from a stream seeded with (world seed, i). `renderer` supplies the camera for
// the motion-blur direction (the image motion of the centre pixel over the exposure time).
void apply_image_effects(const Renderer& renderer, const RenderedFrame& frame, cv::Mat* bgr);
// The same for a frame rendered at a pose of one's own (closed-loop flights): `pose_at` gives the
// camera pose around the frame's time, for the motion blur. apply_image_effects is this with the
// scripted flight (camera_pose_at).
void ApplyImageEffects(const Renderer& renderer, const RenderedFrame& frame,
                       const std::function<Eigen::Isometry3d(double)>& pose_at, cv::Mat* bgr);

// True when any effect is switched on.
bool has_image_effects(const EffectParams& e);

}  // namespace trailscope::trailsim
