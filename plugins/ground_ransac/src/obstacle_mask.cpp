#include "trailscope/ground_ransac/obstacle_mask.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace trailscope::ground_ransac {

bool MaskOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* msg) {
    if (error) *error = msg;
    return false;
  };
  if (detector_width < 1 || detector_height < 1) return fail("detector size must be positive");
  if (!(detector_min_fraction >= 0.0 && detector_min_fraction < 1.0))
    return fail("detector_min_fraction must be in [0, 1)");
  if (!(max_splat_half_side_px >= 0)) return fail("max_splat_half_side_px must be >= 0");
  if (!(min_depth_in_footprints >= 0.0)) return fail("min_depth_in_footprints must be >= 0");
  if (!(seen_through_leaves >= 0.0) || !std::isfinite(seen_through_leaves))
    return fail("seen_through_leaves must be >= 0");
  return true;
}

ObstacleMask RenderObstacleMask(const std::vector<Eigen::Vector3f>& points_cam, double footprint,
                                const PinholeCamera& camera, const MaskOptions& options,
                                const cv::Mat* seen_inverse_depth, const cv::Mat* seen_variance,
                                bool seen_is_dense) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("MaskOptions: " + error);
  if (!camera.IsValid(nullptr)) throw std::invalid_argument("RenderObstacleMask: invalid camera");
  if (!(footprint >= 0.0) || !std::isfinite(footprint))
    throw std::invalid_argument("RenderObstacleMask: footprint must be >= 0");

  ObstacleMask m;
  const int w = camera.width, h = camera.height;
  const cv::Mat* seen =
      options.clear_seen_through && seen_inverse_depth != nullptr && !seen_inverse_depth->empty()
          ? seen_inverse_depth
          : nullptr;
  const cv::Mat* seen_var = seen != nullptr && seen_variance != nullptr && !seen_variance->empty()
                                ? seen_variance
                                : nullptr;
  if (seen != nullptr && (seen->type() != CV_32F || seen->cols != w || seen->rows != h))
    throw std::invalid_argument(
        "RenderObstacleMask: seen inverse depth must be CV_32F of the camera's size");
  if (seen_var != nullptr && (seen_var->type() != CV_32F || seen_var->size() != seen->size()))
    throw std::invalid_argument(
        "RenderObstacleMask: seen variance must be CV_32F like the inverse depth");
  const double behind = options.seen_through_leaves * footprint;
  const bool missing_is_free = seen_is_dense && options.dense_missing_depth_is_free;
  m.depth = cv::Mat::zeros(h, w, CV_32F);
  const double min_z = std::max(options.min_depth_in_footprints * footprint, 1e-12);
  const double half_fx = 0.5 * footprint * camera.fx, half_fy = 0.5 * footprint * camera.fy;
  double z_near = std::numeric_limits<double>::max();  // nearest drawn obstacle, for the grading
  for (const Eigen::Vector3f& p : points_cam) {
    const double z = p.z();
    if (!(z > min_z) || !p.allFinite()) continue;
    const double u = camera.fx * p.x() / z + camera.cx;
    const double v = camera.fy * p.y() / z + camera.cy;
    if (!std::isfinite(u) || !std::isfinite(v)) continue;
    // Pixel coordinates are clamped to [-1, size] before they become ints: below only their place
    // relative to the image matters, and a point near the camera plane (or a huge focal length)
    // projects beyond int's range.
    const auto px = [](double x, int size) {
      return static_cast<int>(std::clamp(x, -1.0, static_cast<double>(size)));
    };
    // Pixel (0,0) is centred at (0,0): the pixel containing u is round(u).
    const int cu = px(std::round(u), w), cv_ = px(std::round(v), h);
    // The footprint [u − a, u + a] (a = f·footprint/2z, capped): every pixel whose centre lies in
    // it, and at least the pixel containing u. (Rounding the half-side down instead left a hole
    // between neighbouring voxels wherever a voxel covers 1–2 pixels: far trunks and crowns.)
    int x0 = cu, x1 = cu, y0 = cv_, y1 = cv_;
    if (options.splat_footprint) {
      const double cap = options.max_splat_half_side_px;
      const double au = std::min(cap, half_fx / z), av = std::min(cap, half_fy / z);
      x0 = std::min(cu, px(std::ceil(u - au), w));
      x1 = std::max(cu, px(std::floor(u + au), w));
      y0 = std::min(cv_, px(std::ceil(v - av), h));
      y1 = std::max(cv_, px(std::floor(v + av), h));
    }
    if (x1 < 0 || x0 >= w || y1 < 0 || y0 >= h) continue;
    if (cu >= 0 && cu < w && cv_ >= 0 && cv_ < h) ++m.points_projected;
    const float zf = static_cast<float>(z);
    z_near = std::min(z_near, z);
    // Inverse depth of a surface clearly behind this voxel.
    const float rho_behind = static_cast<float>(1.0 / (z + behind));
    for (int y = std::max(0, y0); y <= std::min(h - 1, y1); ++y) {
      float* row = m.depth.ptr<float>(y);
      const float* seen_row = seen != nullptr ? seen->ptr<float>(y) : nullptr;
      const float* var_row = seen_var != nullptr ? seen_var->ptr<float>(y) : nullptr;
      for (int x = std::max(0, x0); x <= std::min(w - 1, x1); ++x) {
        if (seen_row != nullptr) {
          if (seen_row[x] > 0.0f) {  // NaN (no depth) fails the test
            const float sigma =
                var_row != nullptr && var_row[x] > 0.0f ? std::sqrt(var_row[x]) : 0.0f;
            if (seen_row[x] + 2.0f * sigma < rho_behind) continue;  // seen through: not drawn
          } else if (missing_is_free) {
            continue;  // a dense map saw nothing in range here
          }
        }
        if (row[x] == 0.0f || zf < row[x]) row[x] = zf;  // z-buffer: nearest obstacle wins
      }
    }
  }
  m.binary = m.depth > 0.0f;  // 255 / 0
  m.graded = cv::Mat::zeros(h, w, CV_8U);
  for (int y = 0; y < h; ++y) {
    const float* d = m.depth.ptr<float>(y);
    uint8_t* g = m.graded.ptr<uint8_t>(y);
    for (int x = 0; x < w; ++x)
      if (d[x] > 0.0f) g[x] = cv::saturate_cast<uint8_t>(std::max(1.0, 255.0 * z_near / d[x]));
  }
  cv::Mat binary_f;
  m.binary.convertTo(binary_f, CV_32F, 1.0 / 255.0);
  cv::resize(binary_f, m.detector_fraction,
             cv::Size(options.detector_width, options.detector_height), 0, 0, cv::INTER_AREA);
  // INTER_AREA leaves float round-off (≈1e-7) in cells with no obstacle pixel at non-integer
  // ratios.
  constexpr double kAreaRoundOff = 1e-5;
  m.detector = m.detector_fraction > std::max(options.detector_min_fraction, kAreaRoundOff);
  m.detector /= 255;
  return m;
}

}  // namespace trailscope::ground_ransac
