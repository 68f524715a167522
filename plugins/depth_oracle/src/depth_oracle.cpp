#include "trailscope/depth_oracle/depth_oracle.h"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

namespace trailscope::depth_oracle {

bool OracleOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (keyframe_every_n < 1) return fail("keyframe_every_n must be >= 1");
  if (!(min_gradient >= 0)) return fail("min_gradient must be >= 0");
  if (max_corners < 1) return fail("max_corners must be >= 1");
  if (!(corner_quality > 0 && corner_quality < 1)) return fail("corner_quality must be in (0, 1)");
  if (!(corner_min_distance_px >= 0)) return fail("corner_min_distance_px must be >= 0");
  if (!(idepth_noise_sigma >= 0)) return fail("idepth_noise_sigma must be >= 0");
  if (!(base_variance > 0)) return fail("base_variance must be > 0");
  // Scales beyond 1e-6..1e6 put inverse depths outside what the float maps hold.
  if (!(scale == 0 || (scale >= 1e-6 && scale <= 1e6)))
    return fail("scale must be 0 (random) or in [1e-6, 1e6]");
  if (scale == 0 && !(random_scale_min >= 1e-6 && random_scale_max >= random_scale_min &&
                      random_scale_max <= 1e6))
    return fail("1e-6 <= random_scale_min <= random_scale_max <= 1e6 required when scale = 0");
  if (!(min_depth_m > 0 && max_depth_m > min_depth_m))
    return fail("0 < min_depth_m < max_depth_m required");
  return true;
}

DepthOracle::DepthOracle(const OracleOptions& options, uint64_t seed) : opt_(options), rng_(seed) {
  std::string err;
  if (!opt_.IsValid(&err)) throw std::invalid_argument("DepthOracle: " + err);
  scale_ = opt_.scale;
  if (scale_ == 0) {
    std::uniform_real_distribution<double> u(std::log(opt_.random_scale_min),
                                             std::log(opt_.random_scale_max));
    scale_ = std::exp(u(rng_));
  }
}

Eigen::Isometry3d DepthOracle::map_pose(const Eigen::Isometry3d& T_world_cam) {
  Eigen::Isometry3d T = T_world_cam;
  if (opt_.origin_at_first_frame) {
    if (!have_origin_) T_origin_inv_ = T_world_cam.inverse(), have_origin_ = true;
    T = T_origin_inv_ * T_world_cam;
  }
  T.translation() *= scale_;  // a similarity: rotations unchanged, distances times the scale
  return T;
}

OracleResult DepthOracle::process(const OracleInput& in) {
  OracleResult r;
  if (in.depth_m.empty() || in.depth_m.type() != CV_32F) {
    r.reason = "depth_m must be a non-empty CV_32F image (metric depth)";
    return r;
  }
  const bool need_image = opt_.density != DepthDensity::kDense;
  if (need_image && (in.bgr.empty() || in.bgr.size() != in.depth_m.size() ||
                     (in.bgr.type() != CV_8UC3 && in.bgr.type() != CV_8U))) {
    r.reason = "semi_dense / sparse selection needs an 8-bit image of the depth's size";
    return r;
  }
  r.ok = true;
  r.scale = scale_;
  r.T_world_cam = map_pose(in.T_world_cam);
  const bool keyframe = frames_ % opt_.keyframe_every_n == 0;
  ++frames_;
  r.is_keyframe = keyframe;
  r.reason = keyframe ? "keyframe" : "tracking";
  if (!keyframe) return r;

  OracleKeyframe& kf = r.keyframe;
  kf.id = next_keyframe_id_++;
  kf.seq = in.seq;
  kf.t_ns = in.t_ns;
  kf.T_world_cam = r.T_world_cam;
  kf.scale = scale_;
  kf.density = opt_.density;
  const int H = in.depth_m.rows, W = in.depth_m.cols;
  // Which pixels carry depth.
  cv::Mat keep(H, W, CV_8U, cv::Scalar(255));
  if (need_image) {
    cv::Mat grey;
    if (in.bgr.channels() == 3)
      cv::cvtColor(in.bgr, grey, cv::COLOR_BGR2GRAY);
    else
      grey = in.bgr;
    if (opt_.density == DepthDensity::kSemiDense) {
      // Central differences, as LSD-SLAM's gradient for minUseGrad.
      keep.setTo(0);
      for (int v = 1; v + 1 < H; ++v) {
        const uint8_t* up = grey.ptr<uint8_t>(v - 1);
        const uint8_t* row = grey.ptr<uint8_t>(v);
        const uint8_t* dn = grey.ptr<uint8_t>(v + 1);
        uint8_t* k = keep.ptr<uint8_t>(v);
        for (int u = 1; u + 1 < W; ++u) {
          const double gx = 0.5 * (row[u + 1] - row[u - 1]), gy = 0.5 * (dn[u] - up[u]);
          if (std::sqrt(gx * gx + gy * gy) >= opt_.min_gradient) k[u] = 255;
        }
      }
    } else {
      std::vector<cv::Point2f> corners;
      // Bounded by the image without changing the outcome (no two corners are farther apart than
      // the diagonal, none are more than the pixels): OpenCV rounds the distance to an int grid
      // cell and crashed on corner_min_distance_px = 1e300.
      const double diagonal = std::hypot(W, H) + 1.0;
      const int max_corners = static_cast<int>(std::min<int64_t>(opt_.max_corners, int64_t{W} * H));
      cv::goodFeaturesToTrack(grey, corners, max_corners, opt_.corner_quality,
                              std::min(opt_.corner_min_distance_px, diagonal));
      keep.setTo(0);
      for (const auto& c : corners) {
        const int u = cvRound(c.x), v = cvRound(c.y);
        if (u >= 0 && v >= 0 && u < W && v < H) keep.at<uint8_t>(v, u) = 255;
      }
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  kf.idepth.create(H, W, CV_32F);
  kf.variance.create(H, W, CV_32F);
  std::normal_distribution<double> noise(
      0.0, opt_.idepth_noise_sigma > 0 ? opt_.idepth_noise_sigma : 1.0);
  const double var_metric = opt_.idepth_noise_sigma * opt_.idepth_noise_sigma + opt_.base_variance;
  // Depth scales by s, so inverse depth by 1/s and its variance by 1/s^2.
  const float var_scaled = static_cast<float>(var_metric / (scale_ * scale_));
  int points = 0;
  for (int v = 0; v < H; ++v) {
    const float* d = in.depth_m.ptr<float>(v);
    const uint8_t* k = keep.ptr<uint8_t>(v);
    float* id = kf.idepth.ptr<float>(v);
    float* var = kf.variance.ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      id[u] = nan, var[u] = nan;
      if (!k[u] || !(d[u] >= opt_.min_depth_m && d[u] <= opt_.max_depth_m)) continue;
      double inv = 1.0 / d[u];
      if (opt_.idepth_noise_sigma > 0) {
        inv += noise(rng_);
        if (!(inv > 0)) continue;  // noise pushed it behind the camera: no estimate
      }
      // The map is float: a value it cannot hold (scale or variance at the ends of double's
      // range) is no estimate rather than an inverse depth of 0 or infinity.
      const float idf = static_cast<float>(inv / scale_);
      if (!(std::isfinite(idf) && idf > 0 && std::isfinite(var_scaled) && var_scaled > 0)) continue;
      id[u] = idf;
      var[u] = var_scaled;
      ++points;
    }
  }
  kf.points = points;
  kf.coverage = static_cast<double>(points) / (static_cast<double>(W) * H);
  return r;
}

}  // namespace trailscope::depth_oracle
