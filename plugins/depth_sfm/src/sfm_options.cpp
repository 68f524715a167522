#include "trailscope/depth_sfm/sfm_options.h"

#include <sstream>

namespace trailscope::depth_sfm {
namespace {

// Collects the first violated condition into *error, prefixed with the struct's name.
class Checker {
 public:
  Checker(const char* name, std::string* error) : name_(name), error_(error) {}
  Checker& require(bool ok, const char* what) {
    if (!ok && ok_) {
      ok_ = false;
      if (error_) *error_ = std::string(name_) + ": " + what;
    }
    return *this;
  }
  bool ok() const { return ok_; }

 private:
  const char* name_;
  std::string* error_;
  bool ok_ = true;
};

}  // namespace

bool FeatureOptions::IsValid(std::string* error) const {
  return Checker("FeatureOptions", error)
      .require(max_features >= 8, "max_features must be >= 8")
      .require(grid_cols >= 1 && grid_rows >= 1, "grid_cols and grid_rows must be >= 1")
      .require(fast_threshold >= 1 && fast_threshold <= 254, "fast_threshold must be in [1, 254]")
      .require(fast_min_threshold >= 1 && fast_min_threshold <= fast_threshold,
               "fast_min_threshold must be in [1, fast_threshold]")
      .require(min_distance_px >= 0, "min_distance_px must be >= 0")
      .require(border_px >= 3, "border_px must be >= 3 (FAST needs a radius-3 circle)")
      .require(klt_window_px >= 5 && klt_window_px % 2 == 1, "klt_window_px must be odd and >= 5")
      .require(klt_pyramid_levels >= 0 && klt_pyramid_levels <= 8,
               "klt_pyramid_levels must be in [0, 8]")
      .require(klt_max_iterations >= 1, "klt_max_iterations must be >= 1")
      .require(klt_epsilon > 0, "klt_epsilon must be > 0")
      .require(klt_min_eigen >= 0, "klt_min_eigen must be >= 0")
      .require(max_forward_backward_px > 0, "max_forward_backward_px must be > 0")
      .ok();
}

bool InitOptions::IsValid(std::string* error) const {
  return Checker("InitOptions", error)
      .require(min_tracks >= 8, "min_tracks must be >= 8")
      .require(min_median_flow_px >= 0, "min_median_flow_px must be >= 0")
      .require(ransac_threshold_px > 0, "ransac_threshold_px must be > 0")
      .require(ransac_max_iterations >= 1, "ransac_max_iterations must be >= 1")
      .require(ransac_probability > 0 && ransac_probability < 1,
               "ransac_probability must be in (0, 1)")
      .require(min_inlier_ratio >= 0 && min_inlier_ratio <= 1, "min_inlier_ratio must be in [0, 1]")
      .require(min_points >= 5, "min_points must be >= 5")
      .require(min_median_parallax_deg >= 0 && min_median_parallax_deg < 90,
               "min_median_parallax_deg must be in [0, 90)")
      .require(max_frames >= 1, "max_frames must be >= 1")
      .ok();
}

bool TriangulationOptions::IsValid(std::string* error) const {
  return Checker("TriangulationOptions", error)
      .require(max_reprojection_error_px > 0, "max_reprojection_error_px must be > 0")
      .require(min_parallax_deg >= 0 && min_parallax_deg < 90,
               "min_parallax_deg must be in [0, 90)")
      .require(min_depth >= 0, "min_depth must be >= 0")
      .ok();
}

bool TrackingOptions::IsValid(std::string* error) const {
  return Checker("TrackingOptions", error)
      .require(ransac_threshold_px > 0, "ransac_threshold_px must be > 0")
      .require(ransac_max_iterations >= 1, "ransac_max_iterations must be >= 1")
      .require(ransac_probability > 0 && ransac_probability < 1,
               "ransac_probability must be in (0, 1)")
      .require(refine_iterations >= 0, "refine_iterations must be >= 0")
      .require(huber_delta_px > 0, "huber_delta_px must be > 0")
      .require(inlier_threshold_px > 0, "inlier_threshold_px must be > 0")
      .require(min_inliers >= 4, "min_inliers must be >= 4")
      .require(min_inlier_ratio >= 0 && min_inlier_ratio <= 1, "min_inlier_ratio must be in [0, 1]")
      .require(max_outlier_frames >= 1, "max_outlier_frames must be >= 1")
      .ok();
}

bool KeyframeOptions::IsValid(std::string* error) const {
  return Checker("KeyframeOptions", error)
      .require(min_parallax_deg > 0 && min_parallax_deg < 90, "min_parallax_deg must be in (0, 90)")
      .require(min_tracked_ratio >= 0 && min_tracked_ratio <= 1,
               "min_tracked_ratio must be in [0, 1]")
      .require(min_tracked_points >= 0, "min_tracked_points must be >= 0")
      .require(min_frames_between >= 1, "min_frames_between must be >= 1")
      .require(max_frames_between == 0 || max_frames_between >= min_frames_between,
               "max_frames_between must be 0 or >= min_frames_between")
      .ok();
}

bool BundleOptions::IsValid(std::string* error) const {
  return Checker("BundleOptions", error)
      .require(window_keyframes >= 2, "window_keyframes must be >= 2")
      .require(huber_delta_px > 0, "huber_delta_px must be > 0")
      .require(max_iterations >= 0, "max_iterations must be >= 0")
      .require(function_tolerance > 0, "function_tolerance must be > 0")
      .require(outlier_threshold_px > 0, "outlier_threshold_px must be > 0")
      .require(pixel_noise_px > 0, "pixel_noise_px must be > 0")
      .require(revision_min_relative_change >= 0, "revision_min_relative_change must be >= 0")
      .require(revision_min_changed_fraction >= 0 && revision_min_changed_fraction <= 1,
               "revision_min_changed_fraction must be in [0, 1]")
      .ok();
}

bool MapOptions::IsValid(std::string* error) const {
  return Checker("MapOptions", error)
      .require(min_observations >= 2, "min_observations must be >= 2")
      .require(reinit_after_lost_frames >= 1, "reinit_after_lost_frames must be >= 1")
      .ok();
}

bool SfmOptions::IsValid(std::string* error) const {
  return features.IsValid(error) && init.IsValid(error) && triangulation.IsValid(error) &&
         tracking.IsValid(error) && keyframes.IsValid(error) && bundle.IsValid(error) &&
         map.IsValid(error);
}

}  // namespace trailscope::depth_sfm
