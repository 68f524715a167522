#include "trailscope/depth_lsd/options.h"

namespace trailscope::depth_lsd {
namespace {
bool Fail(std::string* error, const std::string& msg) {
  if (error) *error = msg;
  return false;
}
}  // namespace

bool LsdOptions::IsValid(std::string* error) const {
  const TrackerOptions& t = tracker;
  if (t.coarsest_level < t.finest_level || t.finest_level < 0 || t.coarsest_level >= kPyramidLevels)
    return Fail(error, "tracker: need 0 <= finest_level <= coarsest_level < 5");
  for (int it : t.max_iterations)
    if (it < 1) return Fail(error, "tracker.max_iterations must be >= 1");
  if (!(t.lambda_success_factor > 0 && t.lambda_success_factor < 1))
    return Fail(error, "tracker.lambda_success_factor must be in (0, 1)");
  if (!(t.lambda_failure_factor > 1))
    return Fail(error, "tracker.lambda_failure_factor must be > 1");
  if (!(t.huber_threshold > 0)) return Fail(error, "tracker.huber_threshold must be > 0");
  if (!(t.min_good_ratio >= 0 && t.min_good_ratio < 1))
    return Fail(error, "tracker.min_good_ratio in [0,1)");
  if (t.max_consecutive_failures < 1) return Fail(error, "tracker.max_consecutive_failures >= 1");
  if (t.border < 1) return Fail(error, "tracker.border must be >= 1");
  const StereoOptions& s = stereo;
  if (!(s.min_use_grad > 0)) return Fail(error, "stereo.min_use_grad must be > 0");
  if (s.candidate_grad_radius < 0 || s.candidate_grad_radius > 3)
    return Fail(error, "stereo.candidate_grad_radius must be in [0, 3]");
  if (!(s.camera_pixel_noise > 0)) return Fail(error, "stereo.camera_pixel_noise must be > 0");
  if (!(s.min_idepth > 0 && s.max_idepth > s.min_idepth))
    return Fail(error, "stereo: 0 < min_idepth < max_idepth");
  if (!(s.max_epl_length >= s.min_epl_length && s.min_epl_length > 0))
    return Fail(error, "stereo: 0 < min_epl_length <= max_epl_length");
  if (s.max_epl_length > 200 || s.init_max_epl_length > 200)
    return Fail(error, "stereo: epipolar crops above 200 px are not supported");
  if (!(s.sample_step > 0)) return Fail(error, "stereo.sample_step must be > 0");
  if (!(s.min_best_ratio >= 1)) return Fail(error, "stereo.min_best_ratio must be >= 1");
  const FilterOptions& f = filter;
  if (!(f.succ_var_inflation >= 1 && f.fail_var_inflation >= 1))
    return Fail(error, "filter: variance inflations must be >= 1");
  // Depths and variances are floats: 1e30 leaves room for the products the filter forms.
  if (!(f.max_var > 0 && f.max_var <= 1e30))
    return Fail(error, "filter.max_var must be in (0, 1e30]");
  if (!(f.random_init_var > 0 && f.random_init_min > 0 && f.random_init_range >= 0))
    return Fail(error, "filter: random init needs var > 0, min > 0, range >= 0");
  // A random depth less certain than max_var would be dropped by the first update.
  if (!(f.random_init_var <= f.max_var))
    return Fail(error, "filter.random_init_var must be at most filter.max_var");
  const RegularizationOptions& r = regularization;
  if (r.radius < 1 || r.radius > 5) return Fail(error, "regularization.radius in [1, 5]");
  if (!(r.depth_smoothing_factor >= 0))
    return Fail(error, "regularization.depth_smoothing_factor >= 0");
  const KeyframeOptions& k = keyframe;
  if (!(k.kf_usage_weight >= 0 && k.kf_dist_weight >= 0))
    return Fail(error, "keyframe weights must be >= 0");
  if (k.initialization_phase_count < 1)
    return Fail(error, "keyframe.initialization_phase_count >= 1");
  if (graph.neighbours < 0) return Fail(error, "graph.neighbours >= 0");
  if (graph.coarsest_level < graph.finest_level || graph.finest_level < 1 ||
      graph.coarsest_level >= kPyramidLevels)
    return Fail(error, "graph: need 1 <= finest_level <= coarsest_level < 5");
  if (!(graph.translation_sigma > 0 && graph.rotation_sigma > 0 && graph.log_scale_sigma > 0))
    return Fail(error, "graph sigmas must be > 0");
  if (graph.final_after_keyframes < 1) return Fail(error, "graph.final_after_keyframes >= 1");
  if (relocalization.max_candidates_per_frame < 1)
    return Fail(error, "relocalization.max_candidates_per_frame >= 1");
  if (two_view.min_parallax_px <= 0 || !(two_view.min_translation_parallax_px >= 0) ||
      two_view.max_wait_frames < 1)
    return Fail(error, "two_view options invalid");
  if (!(two_view.candidate_min_support > 0 && two_view.candidate_min_support <= 1) ||
      !(two_view.ambiguity_margin >= 0 && two_view.ambiguity_margin < 1) ||
      !(two_view.ambiguity_angle_deg >= 0 && two_view.ambiguity_angle_deg < 180))
    return Fail(error,
                "two_view candidate_min_support must be in (0, 1], ambiguity_margin in [0, 1), "
                "ambiguity_angle_deg in [0, 180)");
  if (initialization_phase_updates < 0) return Fail(error, "initialization_phase_updates >= 0");
  return true;
}

}  // namespace trailscope::depth_lsd
