#include "trailscope/ground_ransac/keyframe_cloud.h"

#include <cmath>
#include <stdexcept>

namespace trailscope::ground_ransac {
namespace {

// Inverse-depth fraction used as σ by the support test when the source gives no variance.
constexpr double kSupportFallbackRelativeSigma = 0.05;

inline bool HasDepth(float rho) { return std::isfinite(rho) && rho > 0.0f; }

}  // namespace

bool KeyframeView::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (inverse_depth.empty() || inverse_depth.type() != CV_32FC1)
    return fail("KeyframeView: inverse_depth must be a non-empty CV_32FC1 image");
  if (!variance.empty() && (variance.type() != CV_32FC1 || variance.size() != inverse_depth.size()))
    return fail("KeyframeView: variance must be empty or CV_32FC1 of the depth size");
  std::string reason;
  if (!camera.IsValid(&reason)) return fail("KeyframeView: " + reason);
  if (camera.width != inverse_depth.cols || camera.height != inverse_depth.rows)
    return fail("KeyframeView: camera size differs from the inverse-depth size");
  if (!T_world_cam.IsValid(&reason)) return fail("KeyframeView.T_world_cam: " + reason);
  return true;
}

bool BackProjectionOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (!std::isfinite(max_relative_depth_variance))
    return fail("max_relative_depth_variance must be finite");
  if (support_window < 1 || support_window % 2 == 0) return fail("support_window must be odd >= 1");
  if (min_neighbour_support < 1 || min_neighbour_support > support_window * support_window)
    return fail("min_neighbour_support must be in [1, support_window²]");
  if (!(support_sigmas > 0.0)) return fail("support_sigmas must be > 0");
  return true;
}

std::vector<Eigen::Vector3f> BackProjectKeyframe(const KeyframeView& kf,
                                                 const BackProjectionOptions& options,
                                                 BackProjectionStats* stats_out,
                                                 const Eigen::Vector3d* ground_normal) {
  if (std::string why; !kf.IsValid(&why)) throw std::invalid_argument(why);
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("BackProjectionOptions: " + error);

  const int rows = kf.inverse_depth.rows, cols = kf.inverse_depth.cols;
  const bool has_variance = !kf.variance.empty();
  BackProjectionStats stats;

  // D = 1 / mean inverse depth (the keyframe's scale).
  double sum_rho = 0.0;
  for (int v = 0; v < rows; ++v) {
    const float* rho = kf.inverse_depth.ptr<float>(v);
    for (int u = 0; u < cols; ++u)
      if (HasDepth(rho[u])) {
        sum_rho += rho[u];
        ++stats.pixels_with_depth;
      }
  }
  std::vector<Eigen::Vector3f> points;
  if (stats.pixels_with_depth == 0) {
    if (stats_out) *stats_out = stats;
    return points;
  }
  stats.reference_depth = stats.pixels_with_depth / sum_rho;
  const double max_var_d4 =
      options.max_relative_depth_variance * stats.reference_depth * stats.reference_depth;

  const bool support_test =
      options.neighbour_support_for_semi_dense && kf.density == DepthDensity::kSemiDense;
  const int half = options.support_window / 2;
  points.reserve(stats.pixels_with_depth);
  const double inv_fx = 1.0 / kf.camera.fx, inv_fy = 1.0 / kf.camera.fy;
  const bool height_rule =
      options.confidence_rule == BackProjectionOptions::ConfidenceRule::kHeight &&
      ground_normal != nullptr && ground_normal->allFinite() && ground_normal->squaredNorm() > 0.0;
  const Eigen::Vector3d n = height_rule ? ground_normal->normalized() : Eigen::Vector3d::UnitZ();
  for (int v = 0; v < rows; ++v) {
    const float* rho_row = kf.inverse_depth.ptr<float>(v);
    const float* var_row = has_variance ? kf.variance.ptr<float>(v) : nullptr;
    for (int u = 0; u < cols; ++u) {
      const float rho = rho_row[u];
      if (!HasDepth(rho)) continue;
      double sigma = kSupportFallbackRelativeSigma * rho;
      if (has_variance) {
        const float var = var_row[u];
        if (!std::isfinite(var) || var < 0.0f) {
          ++stats.rejected_variance;
          continue;
        }
        const double d = 1.0 / rho;
        // kHeight: the height error is the depth error times the cosine of ray and normal.
        double cos2 = 1.0;
        if (height_rule) {
          const Eigen::Vector3d ray((u - kf.camera.cx) * inv_fx, (v - kf.camera.cy) * inv_fy, 1.0);
          const double c = n.dot(ray);
          cos2 = c * c / ray.squaredNorm();
        }
        if (options.max_relative_depth_variance > 0.0 && var * d * d * d * d * cos2 > max_var_d4) {
          ++stats.rejected_variance;
          continue;
        }
        sigma = std::sqrt(static_cast<double>(var));
      }
      if (support_test) {
        // Two estimates agree when their difference is within support_sigmas standard deviations
        // of that difference: |ρ_n − ρ| <= k·sqrt(σ² + σ_n²).
        const double k2 = options.support_sigmas * options.support_sigmas;
        int support = 0;
        for (int dv = -half; dv <= half; ++dv) {
          const int vv = v + dv;
          if (vv < 0 || vv >= rows) continue;
          const float* nrow = kf.inverse_depth.ptr<float>(vv);
          const float* nvar = has_variance ? kf.variance.ptr<float>(vv) : nullptr;
          for (int du = -half; du <= half; ++du) {
            const int uu = u + du;
            if (uu < 0 || uu >= cols) continue;
            const float rn = nrow[uu];
            if (!HasDepth(rn)) continue;
            const double var_n =
                has_variance ? nvar[uu] : std::pow(kSupportFallbackRelativeSigma * rn, 2);
            if (!std::isfinite(var_n)) continue;
            const double diff = rn - rho;
            if (diff * diff <= k2 * (sigma * sigma + var_n)) ++support;
          }
        }
        if (support < options.min_neighbour_support) {
          ++stats.rejected_support;
          continue;
        }
      }
      const float depth = 1.0f / rho;
      points.emplace_back(static_cast<float>((u - kf.camera.cx) * inv_fx) * depth,
                          static_cast<float>((v - kf.camera.cy) * inv_fy) * depth, depth);
    }
  }
  stats.points = static_cast<int>(points.size());
  if (stats_out) *stats_out = stats;
  return points;
}

}  // namespace trailscope::ground_ransac
