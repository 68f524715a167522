#include "trailscope/ground_ransac/ground_ransac.h"

#include <stdexcept>

#include "stage_clock.h"

namespace trailscope::ground_ransac {
namespace {

double MsSince(const StageClock& clock) { return clock.ElapsedMs(); }

const GroundRansacOptions& Checked(const GroundRansacOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("GroundRansacOptions: " + error);
  return options;
}

}  // namespace

bool GroundRansacOptions::IsValid(std::string* error) const {
  std::string e;
  auto fail = [&](const char* what) {
    if (error) *error = std::string(what) + ": " + e;
    return false;
  };
  if (!backprojection.IsValid(&e)) return fail("backprojection");
  if (!accumulator.IsValid(&e)) return fail("accumulator");
  if (!segmenter.IsValid(&e)) return fail("segmenter");
  if (!mask.IsValid(&e)) return fail("mask");
  return true;
}

GroundRansac::GroundRansac(const GroundRansacOptions& options, uint64_t seed)
    : options_(Checked(options)),
      accumulator_(options_.accumulator),
      segmenter_(options_.segmenter),
      rng_(seed) {}

GroundResult GroundRansac::Finish(GroundResult result, const std::optional<PinholeCamera>& camera,
                                  const KeyframeView* keyframe) {
  const SegmentationResult& s = result.segmentation;
  result.valid = s.valid;
  result.status = s.status;
  result.reason = s.reason;
  if (s.valid) {
    result.plane = s.plane;
    if (camera) {
      result.attitude = AttitudeFromPlane(s.plane, *camera);
      const StageClock t0;
      // On keyframes the mask also sees the keyframe's own depth (pixels seen through are free).
      result.mask = RenderObstacleMask(s.obstacle_points, s.effective_leaf, *camera, options_.mask,
                                       keyframe ? &keyframe->inverse_depth : nullptr,
                                       keyframe ? &keyframe->variance : nullptr,
                                       keyframe && keyframe->density == DepthDensity::kDense);
      result.timings.mask_ms = MsSince(t0);
    } else {
      result.attitude = AttitudeFromPlane(s.plane, PinholeCamera{1.0, 1.0, 0.0, 0.0, 1, 1});
      result.attitude.horizon_row.reset();  // no intrinsics: no horizon row
    }
  }
  result.timings.segmentation = s.timings;
  return result;
}

std::optional<Eigen::Vector3d> GroundRansac::GroundNormalHint(
    const Similarity3& T_world_cam) const {
  if (!latest_) return std::nullopt;
  return Transformed(latest_->plane_world, T_world_cam.Inverse()).n;
}

GroundResult GroundRansac::ProcessKeyframe(const KeyframeView& kf) {
  const StageClock t_start;
  if (std::string why; !kf.IsValid(&why)) throw std::invalid_argument(why);
  GroundResult result;
  result.keyframe_id = kf.id;
  result.revision = kf.revision;

  StageClock t0;
  const std::optional<Eigen::Vector3d> normal = GroundNormalHint(kf.T_world_cam);
  std::vector<Eigen::Vector3f> points = BackProjectKeyframe(
      kf, options_.backprojection, &result.backprojection, normal ? &*normal : nullptr);
  result.timings.backproject_ms = MsSince(t0);

  t0.Restart();
  result.insert_outcome =
      accumulator_.Insert(kf.id, kf.revision, kf.T_world_cam, std::move(points));
  accumulator_.UnionInCamera(kf.T_world_cam, &union_, &result.keyframes_used);
  result.accumulated_points = static_cast<int>(union_.size());
  result.timings.accumulate_ms = MsSince(t0);

  result.segmentation = segmenter_.Segment(union_, kf.density, &rng_);
  result = Finish(std::move(result), kf.camera, &kf);
  if (result.valid) {
    WorldObstacles w;
    w.keyframe_id = kf.id;
    w.points_world.reserve(result.segmentation.obstacle_points.size());
    const Eigen::Matrix3f sR = (kf.T_world_cam.scale * kf.T_world_cam.rotation).cast<float>();
    const Eigen::Vector3f t = kf.T_world_cam.translation.cast<float>();
    for (const Eigen::Vector3f& p : result.segmentation.obstacle_points)
      w.points_world.push_back(sR * p + t);
    w.footprint_world = result.segmentation.effective_leaf * kf.T_world_cam.scale;
    w.plane_world = Transformed(result.plane, kf.T_world_cam);
    latest_ = std::move(w);
  }
  result.timings.total_ms = MsSince(t_start);
  return result;
}

InsertOutcome GroundRansac::AddKeyframe(const KeyframeView& kf) {
  if (std::string why; !kf.IsValid(&why)) throw std::invalid_argument(why);
  BackProjectionStats stats;
  const std::optional<Eigen::Vector3d> normal = GroundNormalHint(kf.T_world_cam);
  std::vector<Eigen::Vector3f> points =
      BackProjectKeyframe(kf, options_.backprojection, &stats, normal ? &*normal : nullptr);
  return accumulator_.Insert(kf.id, kf.revision, kf.T_world_cam, std::move(points));
}

GroundResult GroundRansac::ProcessCloud(const std::vector<Eigen::Vector3f>& points,
                                        DepthDensity density,
                                        const std::optional<PinholeCamera>& camera) {
  if (camera && !camera->IsValid(nullptr))
    throw std::invalid_argument("ProcessCloud: invalid camera");
  const StageClock t_start;
  GroundResult result;
  result.accumulated_points = static_cast<int>(points.size());
  result.segmentation = segmenter_.Segment(points, density, &rng_);
  result = Finish(std::move(result), camera);
  result.timings.total_ms = MsSince(t_start);
  return result;
}

FrameMaskResult GroundRansac::ReprojectForFrame(const Similarity3& T_world_cam,
                                                const PinholeCamera& camera) const {
  const StageClock t_start;
  if (std::string why; !T_world_cam.IsValid(&why))
    throw std::invalid_argument("ReprojectForFrame: " + why);
  if (!camera.IsValid(nullptr)) throw std::invalid_argument("ReprojectForFrame: invalid camera");
  FrameMaskResult r;
  if (!latest_) {
    r.reason = "no valid ground estimate yet";
    r.ms = MsSince(t_start);
    return r;
  }
  const Similarity3 T_cam_world = T_world_cam.Inverse();
  const Eigen::Matrix3f sR = (T_cam_world.scale * T_cam_world.rotation).cast<float>();
  const Eigen::Vector3f t = T_cam_world.translation.cast<float>();
  std::vector<Eigen::Vector3f> points_cam;
  points_cam.reserve(latest_->points_world.size());
  for (const Eigen::Vector3f& p : latest_->points_world) points_cam.push_back(sR * p + t);
  r.mask = RenderObstacleMask(points_cam, latest_->footprint_world * T_cam_world.scale, camera,
                              options_.mask);
  r.plane = Transformed(latest_->plane_world, T_cam_world);
  r.attitude = AttitudeFromPlane(r.plane, camera);
  r.source_keyframe_id = latest_->keyframe_id;
  r.points = static_cast<int>(points_cam.size());
  r.valid = true;
  r.reason = "ok: obstacles of keyframe " + std::to_string(latest_->keyframe_id) + " re-projected";
  r.ms = MsSince(t_start);
  return r;
}

}  // namespace trailscope::ground_ransac
