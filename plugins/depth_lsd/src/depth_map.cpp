#include "trailscope/depth_lsd/depth_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <opencv2/core/utility.hpp>

namespace trailscope::depth_lsd {
namespace {
constexpr int kWindow = 5;  // 5-sample SSD (algorithms.md)
constexpr int kHalf = kWindow / 2;
constexpr int kMaxSamples = 256;  // upper bound on samples along one epipolar segment
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// Keeps stereo samples this many pixels away from the border (bilinear + window).
constexpr float kStereoBorder = 3.f;

// Inverse-depth EKF update of (mu, var) with observation (z, var_z).
inline void Fuse(float* mu, float* var, float z, float var_z) {
  const float w = *var + var_z;
  *mu = (*mu * var_z + z * *var) / w;
  *var = *var * var_z / w;
}
}  // namespace

DepthMap::DepthMap(const PinholeCamera& K, const LsdOptions& options)
    : K_(K), o_(options), h_(static_cast<size_t>(K.width) * K.height) {}

void DepthMap::SetKeyframeImage(const ImagePyramid& keyframe) {
  candidates_.clear();
  const float g2min = static_cast<float>(o_.stereo.min_use_grad * o_.stereo.min_use_grad);
  const int b = static_cast<int>(kStereoBorder) + 1;
  const cv::Mat& igg = keyframe.igg[0];
  const int r = o_.stereo.candidate_grad_radius, W = K_.width, H = K_.height;
  // Squared gradient magnitude, maximum over the (2r+1)² window (separable: rows, then columns;
  // windows are clipped at the image border).
  std::vector<float> row_max(static_cast<size_t>(W) * H);
  for (int y = 0; y < H; ++y) {
    const float* g = igg.ptr<float>(y);
    float* o = &row_max[static_cast<size_t>(y) * W];
    for (int x = 0; x < W; ++x) {
      float m = 0.f;
      for (int dx = std::max(-r, -x); dx <= std::min(r, W - 1 - x); ++dx)
        m = std::max(m, g[4 * (x + dx) + 3]);
      o[x] = m;
    }
  }
  max_grad2_.assign(static_cast<size_t>(W) * H, 0.f);
  for (int y = 0; y < H; ++y) {
    float* o = &max_grad2_[static_cast<size_t>(y) * W];
    for (int dy = std::max(-r, -y); dy <= std::min(r, H - 1 - y); ++dy) {
      const float* in = &row_max[static_cast<size_t>(y + dy) * W];
      for (int x = 0; x < W; ++x) o[x] = std::max(o[x], in[x]);
    }
  }
  for (int y = b; y < H - b; ++y)
    for (int x = b; x < W - b; ++x)
      if (max_grad2_[y * W + x] >= g2min) candidates_.push_back(y * W + x);
}

void DepthMap::InitializeRandom(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int idx : candidates_) {
    DepthHypothesis& d = h_[idx];
    d.idepth =
        static_cast<float>(o_.filter.random_init_min + o_.filter.random_init_range * uni(*rng));
    d.var = static_cast<float>(o_.filter.random_init_var);
    d.idepth_smoothed = d.idepth;
    d.var_smoothed = d.var;
    d.validity = static_cast<int16_t>(o_.filter.random_init_validity);
    d.valid = true;
  }
}

// Candidates are processed in batches of kStereoBatch: a branch-free geometry stage over the batch
// (vectorises), then the search of the survivors.

// Stage 1 of the epipolar stereo for a batch of candidates (structure of arrays in `g`): epipolar
// direction in the keyframe and the gradient tests along it, the search segment in the frame
// (projections of the inverse-depth range, crop to max_len around the prior, extension to
// min_epl_length) and the patch rescale test. The same float expressions as the per-pixel code they
// replace, as selects instead of early returns; g.ok = 0 marks a geometry reject.
void DepthMap::StereoGeometry(StereoBatch* g, int n, float max_len) const {
  const StereoOptions& so = o_.stereo;
  const float fx = static_cast<float>(K_.fx), fy = static_cast<float>(K_.fy);
  const float cx = static_cast<float>(K_.cx), cy = static_cast<float>(K_.cy);
  const float Wb = K_.width - 1 - kStereoBorder, Hb = K_.height - 1 - kStereoBorder;
  const float Cx = C_.x(), Cy = C_.y(), Cz = C_.z(), tx = t_.x(), ty = t_.y(), tz = t_.z();
  const float r00 = R_(0, 0), r01 = R_(0, 1), r02 = R_(0, 2), r10 = R_(1, 0), r11 = R_(1, 1),
              r12 = R_(1, 2), r20 = R_(2, 0), r21 = R_(2, 1), r22 = R_(2, 2);
  const float min_epl2 = static_cast<float>(so.min_epl_length_squared);
  const float min_grad2 = static_cast<float>(so.min_epl_grad_squared);
  const float min_angle2 = static_cast<float>(so.min_epl_angle_squared);
  const float min_z = static_cast<float>(so.min_point_depth);
  const float min_len = static_cast<float>(so.min_epl_length);
  const float min_rescale = static_cast<float>(so.min_rescale),
              max_rescale = static_cast<float>(so.max_rescale);
  const float ifx = 1.f / fx, ify = 1.f / fy;
#pragma GCC ivdep
  for (int i = 0; i < n; ++i) {
    const float x = g->x[i], y = g->y[i];
    // Epipolar direction: from the epipole (the frame centre's projection) to the pixel, without
    // dividing by C_z so sideways motion works.
    float epx = Cz * (x - cx) - fx * Cx;
    float epy = Cz * (y - cy) - fy * Cy;
    const float ep2 = epx * epx + epy * epy;
    const float inv_ep = 1.f / std::sqrt(ep2);
    epx *= inv_ep, epy *= inv_ep;
    const float g_along = g->gx[i] * epx + g->gy[i] * epy;
    const float g_along2 = g_along * g_along;
    // Every test below is written to fail on NaN (a comparison with NaN is false), so a pose or
    // camera whose geometry is not finite in float rejects the pixel: the keyframe samples at
    // x ± 2·ep were read at NaN coordinates once (fx = 1e200 is inf in float).
    bool bad = !(ep2 >= min_epl2) | !(g_along2 >= min_grad2) | !(g_along2 >= min_angle2 * g->g2[i]);
    const float aex = 2.f * std::abs(epx),
                aey = 2.f * std::abs(epy);  // kHalf = 2 samples each side
    bad |= !((x - aex >= kStereoBorder) & (x + aex <= Wb) & (y - aey >= kStereoBorder) &
             (y + aey <= Hb));
    // Ray of the pixel in the frame: the point at inverse depth d is A + t·d (homogeneous).
    const float xnx = g->xn[i], xny = g->yn[i];
    const float Ax = r00 * xnx + r01 * xny + r02, Ay = r10 * xnx + r11 * xny + r12,
                Az = r20 * xnx + r21 * xny + r22;
    float min_id = g->lo[i], max_id = g->hi[i];
    const float prior = g->prior[i];
    // Keep the near end in front of the camera: A_z + t_z·d ≥ min_z.
    const float max_front = (Az - min_z) / (-tz);
    max_id = tz < 0.f ? std::min(max_id, max_front) : max_id;
    bad |= !(Az + tz * min_id >= min_z) | !(max_id > min_id);
    float qx = Ax + tx * min_id, qy = Ay + ty * min_id, qz = Az + tz * min_id;
    float iz = 1.f / qz;
    float u_far = fx * qx * iz + cx, v_far = fy * qy * iz + cy;
    qx = Ax + tx * max_id, qy = Ay + ty * max_id, qz = Az + tz * max_id;
    iz = 1.f / qz;
    const float u_near = fx * qx * iz + cx, v_near = fy * qy * iz + cy;
    const float dx = u_near - u_far, dy = v_near - v_far;
    float len = std::sqrt(dx * dx + dy * dy);
    bad |= !(len > 1e-4f);  // no disparity over the whole range (pure rotation)
    const float inv_len = 1.f / len;
    const float incx = dx * inv_len, incy = dy * inv_len;
    // The prior's projection: crop centre and the patch orientation/scale below.
    const float q1x = Ax + tx * prior, q1y = Ay + ty * prior, q1z = Az + tz * prior;
    const float iz1 = 1.f / q1z;
    const float u_prior = fx * q1x * iz1 + cx, v_prior = fy * q1y * iz1 + cy;
    // Crop to max_len around the prior (from the far end when the prior is the far end).
    const bool crop = len > max_len;
    const float s_prior = (u_prior - u_far) * incx + (v_prior - v_far) * incy;
    const float s0 = std::min(std::max(s_prior - 0.5f * max_len, 0.f), len - max_len);
    u_far = crop ? u_far + incx * s0 : u_far;
    v_far = crop ? v_far + incy * s0 : v_far;
    len = crop ? max_len : len;
    // ... and extend to the minimum length.
    const bool extend = len < min_len;
    const float ext = 0.5f * (min_len - len);
    u_far = extend ? u_far - incx * ext : u_far;
    v_far = extend ? v_far - incy * ext : v_far;
    len = extend ? min_len : len;
    // Orientation and scale of the keyframe patch in the frame: project the pixel one step along
    // the keyframe epipolar direction at the prior; R·x_n(p + e) = A + R·(e_x/fx, e_y/fy, 0).
    const float ex = epx * ifx, ey = epy * ify;
    const float q2x = q1x + r00 * ex + r01 * ey, q2y = q1y + r10 * ex + r11 * ey,
                q2z = q1z + r20 * ex + r21 * ey;
    const float iz2 = 1.f / q2z;
    const float du = fx * (q2x * iz2 - q1x * iz1), dv = fy * (q2y * iz2 - q1y * iz1);
    const float proj = du * incx + dv * incy;
    const float rescale = std::sqrt(du * du + dv * dv);
    bad |= !((rescale >= min_rescale) & (rescale <= max_rescale));
    // The frame segment itself (its samples are clipped to the image one by one, but only finite
    // coordinates can be).
    bad |= !(std::abs(u_far) + std::abs(v_far) + std::abs(incx) + std::abs(incy) < 1e30f);
    g->epx[i] = epx, g->epy[i] = epy, g->g_along2[i] = g_along2;
    g->Ax[i] = Ax, g->Ay[i] = Ay, g->Az[i] = Az;
    g->u_far[i] = u_far, g->v_far[i] = v_far, g->incx[i] = incx, g->incy[i] = incy, g->len[i] = len;
    g->reverse[i] = proj < 0.f ? 1.f : 0.f;  // the patch runs the other way along the segment
    g->ok[i] = bad ? 0.f : 1.f;
  }
}

// Stage 2 for candidate i of a batch that passed the geometry: keyframe patch along the epipolar
// direction, 5-sample SSD along the frame segment, uniqueness, sub-pixel refinement, inverse depth
// and the ICCV13 observation variance.
DepthMap::StereoOutcome DepthMap::StereoSearch(const ImagePyramid& keyframe,
                                               const ImagePyramid& frame, const StereoBatch& g,
                                               int c, float* out_idepth, float* out_var) const {
  const StereoOptions& so = o_.stereo;
  const float fx = static_cast<float>(K_.fx), fy = static_cast<float>(K_.fy);
  const float cx = static_cast<float>(K_.cx), cy = static_cast<float>(K_.cy);
  const int W = K_.width, H = K_.height;
  const float x = g.x[c], y = g.y[c], epx = g.epx[c], epy = g.epy[c];
  const float g2 = g.g2[c], g_along2 = g.g_along2[c];
  const Eigen::Vector3f A(g.Ax[c], g.Ay[c], g.Az[c]);
  float u_far = g.u_far[c], v_far = g.v_far[c];
  const float incx = g.incx[c], incy = g.incy[c], len = g.len[c];
  // Five keyframe samples along the epipolar direction, and the gradient along the line.
  const float* kimg = keyframe.image[0].ptr<float>();
  const int kstride = static_cast<int>(keyframe.image[0].step1());
  float ks[kWindow];
  for (int j = 0; j < kWindow; ++j)
    ks[j] = SampleBilinear(kimg, kstride, x + (j - kHalf) * epx, y + (j - kHalf) * epy);
  float grad_along_sum = 0.f;
  for (int j = 0; j + 1 < kWindow; ++j) grad_along_sum += (ks[j + 1] - ks[j]) * (ks[j + 1] - ks[j]);
  if (g.reverse[c] != 0.f) std::reverse(ks, ks + kWindow);

  // Sample the frame along the segment (with the window's margin on both ends), clipped to the
  // image; then slide the 5-sample SSD.
  const float step = static_cast<float>(so.sample_step);
  // Clamped in float before the conversion: len / step overflows int for a tiny sample_step.
  const int n_pos =
      static_cast<int>(std::min(static_cast<float>(kMaxSamples - 2 * kHalf - 1), len / step)) + 1;
  float vals[kMaxSamples];
  bool ok[kMaxSamples];
  const float* fimg = frame.image[0].ptr<float>();
  const int fstride = static_cast<int>(frame.image[0].step1());
  const int n_samples = n_pos + 2 * kHalf;
  auto inside = [&](float u, float v) {
    return u >= kStereoBorder && v >= kStereoBorder && u <= W - 1 - kStereoBorder &&
           v <= H - 1 - kStereoBorder;
  };
  // The samples lie on a segment: when both ends are inside the (convex) image rectangle, all are.
  const float s_first = -kHalf * step, s_last = (n_samples - 1 - kHalf) * step;
  const bool all_inside = inside(u_far + incx * s_first, v_far + incy * s_first) &&
                          inside(u_far + incx * s_last, v_far + incy * s_last);
  for (int i = 0; i < n_samples; ++i) {
    const float s = (i - kHalf) * step;
    const float u = u_far + incx * s, v = v_far + incy * s;
    ok[i] = all_inside || inside(u, v);
    vals[i] = ok[i] ? SampleBilinear(fimg, fstride, u, v) : 0.f;
  }
  float ssd[kMaxSamples];
  int best = -1;
  float best_e = std::numeric_limits<float>::max();
  for (int k = 0; k < n_pos; ++k) {
    if (!(ok[k] && ok[k + 2 * kHalf])) {
      ssd[k] = std::numeric_limits<float>::max();
      continue;
    }
    float e = 0.f;
    for (int j = 0; j < kWindow; ++j) {
      const float d = vals[k + j] - ks[j];
      e += d * d;
    }
    ssd[k] = e;
    if (e < best_e) best_e = e, best = k;
  }
  if (best < 0) return StereoOutcome::kGeometry;
  float second_e = std::numeric_limits<float>::max();
  for (int k = 0; k < n_pos; ++k)
    if (std::abs(k - best) > 1 && ssd[k] < second_e) second_e = ssd[k];
  if (best_e > so.max_ssd + so.ssd_grad_factor * std::sqrt(grad_along_sum))
    return StereoOutcome::kFailedMatch;
  if (second_e < std::numeric_limits<float>::max() && best_e * so.min_best_ratio > second_e)
    return StereoOutcome::kFailedMatch;

  // Sub-pixel refinement: parabola through the SSD at best−1, best, best+1.
  float offset = 0.f;
  bool subpixel = false;
  if (best > 0 && best + 1 < n_pos && ssd[best - 1] < std::numeric_limits<float>::max() &&
      ssd[best + 1] < std::numeric_limits<float>::max()) {
    const float a = ssd[best - 1], b = ssd[best], c = ssd[best + 1];
    const float den = a - 2.f * b + c;
    if (den > 1e-6f) {
      offset = std::clamp(0.5f * (a - c) / den, -0.5f, 0.5f);
      subpixel = true;
    }
  }
  const float s_match = (best + offset) * step;
  const float mu = u_far + incx * s_match, mv = v_far + incy * s_match;

  // Inverse depth from the match: solve π(A + t·d) = m on the better-conditioned axis.
  const bool use_x = std::abs(incx) >= std::abs(incy);
  auto idepth_at = [&](float u, float v) {
    if (use_x) {
      const float mx = (u - cx) / fx;
      return (A.x() - mx * A.z()) / (mx * t_.z() - t_.x());
    }
    const float my = (v - cy) / fy;
    return (A.y() - my * A.z()) / (my * t_.z() - t_.y());
  };
  const float id = idepth_at(mu, mv);
  const float id2 = idepth_at(mu + incx * step, mv + incy * step);
  if (!std::isfinite(id) || !std::isfinite(id2)) return StereoOutcome::kGeometry;
  if (id < 0.f) return StereoOutcome::kFailedMatch;
  const float alpha = std::abs(id2 - id) / step;  // inverse depth per pixel of disparity

  // ICCV13 eq. (6)-(8): σ² = α²·(sampling + geometric + photometric).
  const float sampling =
      static_cast<float>(subpixel ? so.sampling_var_subpixel : so.sampling_var_integer) * step *
      step;
  const float geometric = static_cast<float>(so.geometric_line_var) * g2 / g_along2;
  const float grad_along_mean = grad_along_sum / (kWindow - 1);
  const float sigma_i2 = static_cast<float>(so.camera_pixel_noise * so.camera_pixel_noise);
  const float photometric =
      static_cast<float>(so.photometric_factor) * sigma_i2 / (grad_along_mean + 1e-6f);
  *out_idepth = id;
  *out_var = alpha * alpha * (sampling + geometric + photometric);
  return StereoOutcome::kOk;
}

StereoStats DepthMap::Update(const ImagePyramid& keyframe, const ImagePyramid& frame,
                             const SE3& T_frame_kf, double max_epl_length) {
  StereoStats st;
  st.candidates = static_cast<int>(candidates_.size());
  R_ = T_frame_kf.rotation().cast<float>();
  t_ = T_frame_kf.translation().cast<float>();
  C_ = -(R_.transpose() * t_);
  if (t_.norm() < o_.stereo.min_baseline) {
    st.skipped_baseline = true;
    return st;
  }
  const double max_len = max_epl_length > 0 ? max_epl_length : o_.stereo.max_epl_length;
  const FilterOptions& fo = o_.filter;
  {
    const float fx = static_cast<float>(K_.fx), fy = static_cast<float>(K_.fy);
    const float cx = static_cast<float>(K_.cx), cy = static_cast<float>(K_.cy);
    xn_x_.resize(K_.width), xn_y_.resize(K_.height);
    for (int x = 0; x < K_.width; ++x) xn_x_[x] = (x - cx) / fx;
    for (int y = 0; y < K_.height; ++y) xn_y_[y] = (y - cy) / fy;
  }
  const cv::Mat& kigg = keyframe.igg[0];
  // Batches of candidates; each writes only its own pixels' hypotheses and counts into its own
  // stats, so the batches may run in parallel (--threads) with the same result for any count.
  const int n_cand = static_cast<int>(candidates_.size());
  const int n_batches = (n_cand + kStereoBatch - 1) / kStereoBatch;
  std::mutex st_mutex;
  cv::parallel_for_(cv::Range(0, n_batches), [&](const cv::Range& batches) {
    StereoStats part;
    StereoBatch g;
    for (int bi = batches.start; bi < batches.end; ++bi) {
      const int b0 = bi * kStereoBatch;
      const int n = std::min(kStereoBatch, n_cand - b0);
      for (int i = 0; i < n; ++i) {
        const int idx = candidates_[b0 + i];
        const int y = idx / K_.width, x = idx - y * K_.width;
        const float* gp = kigg.ptr<float>(y) + 4 * x;
        g.x[i] = static_cast<float>(x), g.y[i] = static_cast<float>(y);
        g.xn[i] = xn_x_[x], g.yn[i] = xn_y_[y];
        g.gx[i] = gp[1], g.gy[i] = gp[2], g.g2[i] = gp[3];
        const DepthHypothesis& d = h_[idx];
        if (d.valid) {
          const double sd = std::sqrt(static_cast<double>(d.var));
          g.lo[i] = static_cast<float>(
              std::max(o_.stereo.min_idepth, d.idepth - o_.stereo.search_sigmas * sd));
          g.hi[i] = static_cast<float>(
              std::min(o_.stereo.max_idepth, d.idepth + o_.stereo.search_sigmas * sd));
          g.prior[i] = d.idepth;
        } else {
          g.lo[i] = static_cast<float>(o_.stereo.min_idepth),
          g.hi[i] = static_cast<float>(o_.stereo.max_idepth);
          g.prior[i] = g.lo[i];
        }
      }
      StereoGeometry(&g, n, static_cast<float>(max_len));
      for (int i = 0; i < n; ++i) {
        const int idx = candidates_[b0 + i];
        DepthHypothesis& d = h_[idx];
        float z, var_z;
        const StereoOutcome r = g.ok[i] != 0.f ? StereoSearch(keyframe, frame, g, i, &z, &var_z)
                                               : StereoOutcome::kGeometry;
        if (r == StereoOutcome::kGeometry) {
          ++part.skipped_geometry;
          continue;
        }
        if (r == StereoOutcome::kFailedMatch) {
          ++part.failed_match;
          if (d.valid) {
            d.validity = static_cast<int16_t>(d.validity - fo.validity_decrement);
            if (d.validity < 0) d.valid = false, ++part.dropped;
          }
          continue;
        }
        if (!d.valid) {
          if (var_z > fo.max_var) {
            ++part.failed_match;
            continue;
          }
          d.idepth = z, d.var = var_z;
          d.validity = static_cast<int16_t>(fo.validity_initial);
          d.valid = true;
          ++part.created;
          continue;
        }
        const float diff = z - d.idepth;
        const double k = fo.consistency_sigmas;
        if (diff * diff > k * k * (var_z + d.var)) {
          // Inconsistent: trust the hypothesis less, drop it when it becomes useless.
          d.var *= static_cast<float>(fo.fail_var_inflation);
          ++part.inconsistent;
          if (d.var > fo.max_var) d.valid = false, ++part.dropped;
          continue;
        }
        d.var *= static_cast<float>(fo.succ_var_inflation);  // prediction: σ² inflated by 1%
        Fuse(&d.idepth, &d.var, z, var_z);
        d.validity =
            static_cast<int16_t>(std::min(fo.validity_max, d.validity + fo.validity_increment));
        ++part.fused;
      }
    }
    std::lock_guard<std::mutex> lock(st_mutex);
    st.created += part.created, st.fused += part.fused, st.inconsistent += part.inconsistent;
    st.dropped += part.dropped, st.failed_match += part.failed_match;
    st.skipped_geometry += part.skipped_geometry;
  });
  return st;
}

int DepthMap::Regularize() {
  const RegularizationOptions& ro = o_.regularization;
  const double base = ro.reg_dist_var_base * ro.depth_smoothing_factor;
  const float reg_dist_var = static_cast<float>(base * base);
  const float out2 = static_cast<float>(ro.outlier_sigmas * ro.outlier_sigmas);
  const int r = ro.radius, W = K_.width, H = K_.height;
  // Structure-of-arrays copy (contiguous floats) of the raw state; invalid pixels have var = −1.
  std::vector<float> id(h_.size()), var(h_.size());
  for (size_t i = 0; i < h_.size(); ++i) {
    id[i] = h_[i].idepth;
    var[i] = h_[i].valid ? h_[i].var : -1.f;
  }
  int n_in = 0;
  for (const float v : var) n_in += v >= 0.f;
  if (n_in < ro.sparse_below_fraction * static_cast<double>(h_.size())) {
    // Sparse maps (trailsim: ~6% of the pixels): visit only valid centres and their valid
    // neighbours, in the dense pass's (dy, dx) order with the same float operations, so both
    // paths give bit-identical results (a skipped neighbour adds exactly 0 there).
    int n_valid = 0;
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const int i = y * W + x;
        const float cv = var[i];
        if (cv < 0.f) continue;
        const float ci = id[i];
        float a = 0.f, b = 0.f, c = 0.f;
        for (int dy = -r; dy <= r; ++dy) {
          const int yy = y + dy;
          if (yy < 0 || yy >= H) continue;
          for (int dx = -r; dx <= r; ++dx) {
            const int xx = x + dx;
            if (xx < 0 || xx >= W) continue;
            const float v = var[yy * W + xx];
            if (v < 0.f) continue;
            const float in = id[yy * W + xx];
            const float diff = in - ci;
            if (!(diff * diff <= out2 * (v + cv))) continue;
            const float dvar = reg_dist_var * static_cast<float>(dx * dx + dy * dy);
            const float w = 1.f / (std::max(v, 0.f) + dvar + 1e-12f);
            a += w;
            b += w * in;
            c += 1.f;
          }
        }
        DepthHypothesis& h = h_[i];
        if (c - 1.f < static_cast<float>(ro.min_valid_neighbours)) {
          h.valid = false;
          continue;
        }
        h.idepth_smoothed = b / a;
        h.var_smoothed = h.var;
        ++n_valid;
      }
    }
    return n_valid;
  }
  // Row-wise accumulation: for each window offset, one contiguous, branch-free pass over the row
  // (vectorises); then the per-pixel decision. The neighbour weight 1/(σ² + dist_var) takes one of
  // a few distances (dx² + dy² ∈ {0,1,2,4,5,8} for r = 2), so each image row's reciprocals are
  // computed once per distance into a ring of 2r+1 rows instead of once per window offset (same
  // expression, bit-identical results, a sixth of the divisions).
  std::vector<int> d2_index((2 * r * r) + 1, -1);
  std::vector<float> d2_var;
  for (int dy = 0; dy <= r; ++dy)
    for (int dx = 0; dx <= r; ++dx) {
      const int d2 = dx * dx + dy * dy;
      if (d2_index[d2] >= 0) continue;
      d2_index[d2] = static_cast<int>(d2_var.size());
      d2_var.push_back(reg_dist_var * static_cast<float>(d2));
    }
  const int n_d2 = static_cast<int>(d2_var.size()), ring = 2 * r + 1;
  std::vector<float> recip(static_cast<size_t>(ring) * n_d2 * W);
  auto recip_row = [&](int yy, int di) {
    return &recip[(static_cast<size_t>(yy % ring) * n_d2 + di) * W];
  };
  auto fill_recip = [&](int yy) {
    const float* __restrict vn = &var[yy * W];
    for (int di = 0; di < n_d2; ++di) {
      const float dvar = d2_var[di];
      float* __restrict o = recip_row(yy, di);
      for (int x = 0; x < W; ++x) o[x] = 1.f / (std::max(vn[x], 0.f) + dvar + 1e-12f);
    }
  };
  for (int yy = 0; yy < std::min(r, H); ++yy) fill_recip(yy);
  std::vector<float> sw(W), sv(W), cnt(W);
  int n_valid = 0;
  for (int y = 0; y < H; ++y) {
    if (y + r < H) fill_recip(y + r);
    std::fill(sw.begin(), sw.end(), 0.f);
    std::fill(sv.begin(), sv.end(), 0.f);
    std::fill(cnt.begin(), cnt.end(), 0.f);
    const float* ic = &id[y * W];
    const float* vc = &var[y * W];
    for (int dy = -r; dy <= r; ++dy) {
      const int yy = y + dy;
      if (yy < 0 || yy >= H) continue;
      for (int dx = -r; dx <= r; ++dx) {
        const float* __restrict rw = recip_row(yy, d2_index[dx * dx + dy * dy]) + dx;
        const float* __restrict in = &id[yy * W + dx];
        const float* __restrict vn = &var[yy * W + dx];
        const float* __restrict ci = ic;
        const float* __restrict cv = vc;
        float* __restrict a = sw.data();
        float* __restrict b = sv.data();
        float* __restrict c = cnt.data();
        const int x0 = std::max(0, -dx), x1 = std::min(W, W - dx);
        for (int x = x0; x < x1; ++x) {
          const float diff = in[x] - ci[x];
          const float v = vn[x];
          const bool m = (v >= 0.f) & (diff * diff <= out2 * (v + cv[x]));
          // A product, not a select, so the load is unconditional and the loop if-converts
          // (w ≥ 0 finite: w·1 = w, w·0 = 0, the same values as the select).
          const float mf = m ? 1.f : 0.f;
          const float w = rw[x] * mf;
          a[x] += w;
          b[x] += w * in[x];
          c[x] += mf;
        }
      }
    }
    for (int x = 0; x < W; ++x) {
      if (vc[x] < 0.f) continue;
      DepthHypothesis& c = h_[y * W + x];
      if (cnt[x] - 1.f < static_cast<float>(ro.min_valid_neighbours)) {
        c.valid = false;  // decided on the pre-update copy, so the order of pixels does not matter
        continue;
      }
      c.idepth_smoothed = sv[x] / sw[x];
      c.var_smoothed = c.var;  // LSD keeps the filter variance; smoothing is not new evidence
      ++n_valid;
    }
  }
  return n_valid;
}

int DepthMap::FillHoles(const ImagePyramid& keyframe) {
  const RegularizationOptions& ro = o_.regularization;
  const int W = K_.width, H = K_.height, r = ro.radius;
  if (max_grad2_.size() != h_.size()) SetKeyframeImage(keyframe);
  const float g2min = static_cast<float>(ro.hole_fill_min_grad * ro.hole_fill_min_grad);
  // Validity-counter sums of the window's hypotheses by a separable box sum (cheap); the
  // inverse-variance weighted mean only where a hole qualifies. Decided on the map before this
  // pass (fills do not cascade; filled pixels have validity 0, so they let the map grow further
  // only once stereo has confirmed them).
  std::vector<int> validity(h_.size());
  for (size_t i = 0; i < h_.size(); ++i)
    validity[i] = h_[i].valid ? std::max<int>(h_[i].validity, 0) : 0;
  std::vector<int> row_sum(h_.size(), 0);
  for (int y = 0; y < H; ++y) {
    const int* v = &validity[static_cast<size_t>(y) * W];
    int* o = &row_sum[static_cast<size_t>(y) * W];
    for (int x = r; x < W - r; ++x) {
      int c = 0;
      for (int dx = -r; dx <= r; ++dx) c += v[x + dx];
      o[x] = c;
    }
  }
  std::vector<int> fill;
  std::vector<int> col(W);
  for (int y = r; y < H - r; ++y) {
    std::fill(col.begin(), col.end(), 0);
    for (int dy = -r; dy <= r; ++dy) {
      const int* rs = &row_sum[static_cast<size_t>(y + dy) * W];
      for (int x = 0; x < W; ++x) col[x] += rs[x];
    }
    const float* g = &max_grad2_[static_cast<size_t>(y) * W];
    for (int x = r; x < W - r; ++x)
      if (!h_[y * W + x].valid && g[x] >= g2min && col[x] > ro.hole_fill_min_validity_sum)
        fill.push_back(y * W + x);
  }
  std::vector<float> fill_id(fill.size());
  for (size_t k = 0; k < fill.size(); ++k) {
    const int y = fill[k] / W, x = fill[k] - y * W;
    double sw = 0, swd = 0;
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const DepthHypothesis& d = h_[(y + dy) * W + x + dx];
        if (!d.valid) continue;
        const double w = 1.0 / d.var;
        sw += w, swd += w * d.idepth;
      }
    fill_id[k] = static_cast<float>(swd / sw);
  }
  for (size_t k = 0; k < fill.size(); ++k) {
    DepthHypothesis& d = h_[fill[k]];
    d.idepth = d.idepth_smoothed = fill_id[k];
    d.var = d.var_smoothed = static_cast<float>(o_.filter.random_init_var);
    d.validity = 0;
    d.valid = true;
  }
  return static_cast<int>(fill.size());
}

DepthMap DepthMap::FromImages(const PinholeCamera& K, const LsdOptions& options,
                              const cv::Mat& idepth, const cv::Mat& var) {
  DepthMap m(K, options);
  for (int y = 0; y < K.height; ++y)
    for (int x = 0; x < K.width; ++x) {
      const float id = idepth.at<float>(y, x), v = var.at<float>(y, x);
      if (!(id > 0.f) || !(v > 0.f)) continue;
      DepthHypothesis& d = m.h_[y * K.width + x];
      d.idepth = d.idepth_smoothed = id;
      d.var = d.var_smoothed = v;
      d.validity = static_cast<int16_t>(options.filter.validity_initial);
      d.valid = true;
    }
  return m;
}

DepthMap DepthMap::Propagate(const DepthMap& old_map, const cv::Mat& old_image,
                             const ImagePyramid& new_kf, const SE3& T_new_old,
                             PropagationStats* stats) {
  DepthMap out(old_map.K_, old_map.o_);
  PropagationStats st;
  const PinholeCamera& K = old_map.K_;
  const KeyframeOptions& ko = old_map.o_.keyframe;
  const Eigen::Matrix3f R = T_new_old.rotation().cast<float>();
  const Eigen::Vector3f t = T_new_old.translation().cast<float>();
  const float fx = static_cast<float>(K.fx), fy = static_cast<float>(K.fy);
  const float cx = static_cast<float>(K.cx), cy = static_cast<float>(K.cy);
  const float k2 =
      static_cast<float>(ko.propagation_occlusion_sigmas * ko.propagation_occlusion_sigmas);
  const float min_grad2 = static_cast<float>(ko.propagation_min_grad * ko.propagation_min_grad);
  const int W = K.width, H = K.height;
  out.SetKeyframeImage(new_kf);  // candidates and the window-maximum gradient of the new keyframe
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const DepthHypothesis& s = old_map.h_[y * W + x];
      if (!s.valid) continue;
      if (s.validity < ko.propagation_min_validity) {
        ++st.unconfirmed;
        continue;
      }
      const Eigen::Vector3f p((x - cx) / fx / s.idepth, (y - cy) / fy / s.idepth, 1.f / s.idepth);
      const Eigen::Vector3f q = R * p + t;
      if (q.z() <= 0) {
        ++st.outside;
        continue;
      }
      const int u = static_cast<int>(std::lround(fx * q.x() / q.z() + cx));
      const int v = static_cast<int>(std::lround(fy * q.y() / q.z() + cy));
      if (u < 1 || v < 1 || u >= W - 1 || v >= H - 1) {
        ++st.outside;
        continue;
      }
      // A hypothesis that lands on a pixel too flat for stereo in the new keyframe could never be
      // observed (hence never corrected or dropped) again: it would be carried through every later
      // keyframe, and such stale depths piled up (docs/notes/2026-12-14-depth-lsd-options.md,
      // propagation_min_grad). Hole filling re-creates flat pixels from their neighbours.
      if (out.max_grad2_[v * W + u] < min_grad2) {
        ++st.flat;
        continue;
      }
      const float i_old = old_image.at<float>(y, x);
      const float i_new = new_kf.image[0].at<float>(v, u);
      if (std::abs(i_old - i_new) > ko.propagation_max_intensity_diff) {
        ++st.rejected_photometric;
        continue;
      }
      const float id_new = 1.f / q.z();
      const float ratio = id_new / s.idepth;
      const float var_new =
          s.var * ratio * ratio * ratio * ratio;  // (d_new/d_old)⁴ (algorithms.md)
      DepthHypothesis& d = out.h_[v * W + u];
      if (d.valid) {
        const float diff = id_new - d.idepth;
        if (diff * diff > k2 * (var_new + d.var)) {
          ++st.occluded;
          if (id_new < d.idepth) continue;  // farther: occluded by what is there
        } else {
          Fuse(&d.idepth, &d.var, id_new, var_new);
          d.validity = std::max(d.validity, s.validity);
          d.idepth_smoothed = d.idepth, d.var_smoothed = d.var;
          ++st.fused;
          continue;
        }
      }
      d.idepth = d.idepth_smoothed = id_new;
      d.var = d.var_smoothed = var_new;
      d.validity = s.validity;
      d.valid = true;
      ++st.carried;
    }
  }
  if (stats) *stats = st;
  return out;
}

double DepthMap::MeanIdepth(int* count) const {
  double sum = 0;
  int n = 0;
  for (const auto& d : h_)
    if (d.valid) sum += d.idepth, ++n;
  if (count) *count = n;
  return n > 0 ? sum / n : 0.0;
}

void DepthMap::ScaleIdepth(double f) {
  const float ff = static_cast<float>(f), f2 = ff * ff;
  for (auto& d : h_) {
    d.idepth *= ff, d.idepth_smoothed *= ff;
    d.var *= f2, d.var_smoothed *= f2;
  }
}

int DepthMap::CountValid() const {
  int n = 0;
  for (const auto& d : h_) n += d.valid ? 1 : 0;
  return n;
}

cv::Mat DepthMap::IdepthImage(bool smoothed) const {
  cv::Mat m(K_.height, K_.width, CV_32F);
  float* p = m.ptr<float>();
  for (size_t i = 0; i < h_.size(); ++i)
    p[i] = h_[i].valid ? (smoothed ? h_[i].idepth_smoothed : h_[i].idepth) : kNaN;
  return m;
}

cv::Mat DepthMap::VarianceImage(bool smoothed) const {
  cv::Mat m(K_.height, K_.width, CV_32F);
  float* p = m.ptr<float>();
  for (size_t i = 0; i < h_.size(); ++i)
    p[i] = h_[i].valid ? (smoothed ? h_[i].var_smoothed : h_[i].var) : kNaN;
  return m;
}

}  // namespace trailscope::depth_lsd
