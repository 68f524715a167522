#include "depth_lsd/depth_map.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace trailscope::lsd {
namespace {
constexpr int kWindow = 5;          // 5-sample SSD (algorithms.md)
constexpr int kHalf = kWindow / 2;
constexpr int kMaxSamples = 256;    // upper bound on samples along one epipolar segment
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

DepthMap::DepthMap(const Intrinsics& K, const LsdOptions& options)
    : K_(K), o_(options), h_(static_cast<size_t>(K.width) * K.height) {}

void DepthMap::SetKeyframeImage(const ImagePyramid& keyframe) {
  candidates_.clear();
  const float g2min = static_cast<float>(o_.stereo.min_use_grad * o_.stereo.min_use_grad);
  const int b = static_cast<int>(kStereoBorder) + 1;
  const cv::Mat& igg = keyframe.igg[0];
  const int r = o_.stereo.candidate_grad_radius;
  for (int y = b; y < K_.height - b; ++y) {
    for (int x = b; x < K_.width - b; ++x) {
      float g2 = 0.f;
      for (int dy = -r; dy <= r; ++dy) {
        const float* row = igg.ptr<float>(y + dy);
        for (int dx = -r; dx <= r; ++dx) g2 = std::max(g2, row[4 * (x + dx) + 3]);
      }
      if (g2 >= g2min) candidates_.push_back(y * K_.width + x);
    }
  }
}

void DepthMap::InitializeRandom(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int idx : candidates_) {
    DepthHypothesis& d = h_[idx];
    d.idepth = static_cast<float>(o_.filter.random_init_min + o_.filter.random_init_range * uni(*rng));
    d.var = static_cast<float>(o_.filter.random_init_var);
    d.idepth_smoothed = d.idepth;
    d.var_smoothed = d.var;
    d.validity = static_cast<int16_t>(o_.filter.random_init_validity);
    d.valid = true;
  }
}

DepthMap::StereoOutcome DepthMap::LineStereo(const ImagePyramid& keyframe, const ImagePyramid& frame,
                                             int x, int y, double min_id, double max_id,
                                             double prior_id, double max_len, float* out_idepth,
                                             float* out_var) const {
  const StereoOptions& so = o_.stereo;
  const float fx = static_cast<float>(K_.fx), fy = static_cast<float>(K_.fy);
  const float cx = static_cast<float>(K_.cx), cy = static_cast<float>(K_.cy);
  const int W = K_.width, H = K_.height;

  // Epipolar direction in the keyframe: from the epipole (the frame centre's projection) to the
  // pixel, computed without dividing by C_z so sideways motion works.
  float epx = C_.z() * (x - cx) - fx * C_.x();
  float epy = C_.z() * (y - cy) - fy * C_.y();
  const float ep2 = epx * epx + epy * epy;
  if (ep2 < so.min_epl_length_squared) return StereoOutcome::kGeometry;
  const float* g = keyframe.igg[0].ptr<float>(y) + 4 * x;
  const float gx = g[1], gy = g[2], g2 = g[3];
  const float inv_ep = 1.f / std::sqrt(ep2);
  epx *= inv_ep, epy *= inv_ep;
  const float g_along = gx * epx + gy * epy;
  const float g_along2 = g_along * g_along;
  if (g_along2 < so.min_epl_grad_squared) return StereoOutcome::kGeometry;
  if (g_along2 < so.min_epl_angle_squared * g2) return StereoOutcome::kGeometry;

  // Five keyframe samples along the epipolar direction, and the gradient along the line.
  const float* kimg = keyframe.image[0].ptr<float>();
  const int kstride = static_cast<int>(keyframe.image[0].step1());
  if (x - kHalf * std::abs(epx) < kStereoBorder || x + kHalf * std::abs(epx) > W - 1 - kStereoBorder ||
      y - kHalf * std::abs(epy) < kStereoBorder || y + kHalf * std::abs(epy) > H - 1 - kStereoBorder)
    return StereoOutcome::kGeometry;
  float ks[kWindow];
  for (int j = 0; j < kWindow; ++j)
    ks[j] = SampleBilinear(kimg, kstride, x + (j - kHalf) * epx, y + (j - kHalf) * epy);
  float grad_along_sum = 0.f;
  for (int j = 0; j + 1 < kWindow; ++j) grad_along_sum += (ks[j + 1] - ks[j]) * (ks[j + 1] - ks[j]);

  // Ray of the pixel in the frame: point at inverse depth d is R·x_n + t·d (homogeneous).
  const Eigen::Vector3f xn((x - cx) / fx, (y - cy) / fy, 1.f);
  const Eigen::Vector3f A = R_ * xn;
  const float min_z = static_cast<float>(so.min_point_depth);
  // Keep the near end in front of the camera: A_z + t_z·d ≥ min_z.
  if (t_.z() < 0) max_id = std::min<double>(max_id, (A.z() - min_z) / (-t_.z()));
  if (A.z() + t_.z() * min_id < min_z || max_id <= min_id) return StereoOutcome::kGeometry;
  auto project = [&](double d, float* u, float* v) {
    const Eigen::Vector3f q = A + t_ * static_cast<float>(d);
    *u = fx * q.x() / q.z() + cx;
    *v = fy * q.y() / q.z() + cy;
  };
  float u_far, v_far, u_near, v_near;
  project(min_id, &u_far, &v_far);
  project(max_id, &u_near, &v_near);
  float dx = u_near - u_far, dy = v_near - v_far;
  float len = std::sqrt(dx * dx + dy * dy);
  if (!(len > 1e-4f)) {
    // No disparity over the whole range (pure rotation): direction from the keyframe's epipolar
    // direction is not defined here; nothing to measure.
    return StereoOutcome::kGeometry;
  }
  const float incx = dx / len, incy = dy / len;
  // Crop to max_len around the prior (or from the far end when the prior is the far end), extend
  // to min length.
  if (len > max_len) {
    float u_prior, v_prior;
    project(prior_id, &u_prior, &v_prior);
    float s_prior = (u_prior - u_far) * incx + (v_prior - v_far) * incy;
    float s0 = std::clamp(s_prior - 0.5f * static_cast<float>(max_len), 0.f, len - static_cast<float>(max_len));
    u_far += incx * s0, v_far += incy * s0;
    len = static_cast<float>(max_len);
  }
  if (len < so.min_epl_length) {
    const float ext = 0.5f * (static_cast<float>(so.min_epl_length) - len);
    u_far -= incx * ext, v_far -= incy * ext;
    len = static_cast<float>(so.min_epl_length);
  }
  // Orientation and scale of the keyframe patch in the frame: project the pixel one step along the
  // keyframe epipolar direction at the prior inverse depth.
  {
    // R·x_n(p + e) = A + R·(e_x/fx, e_y/fy, 0).
    const Eigen::Vector3f q1 = A + t_ * static_cast<float>(prior_id);
    const Eigen::Vector3f q2 = q1 + R_.col(0) * (epx / fx) + R_.col(1) * (epy / fy);
    const float du = fx * (q2.x() / q2.z() - q1.x() / q1.z()), dv = fy * (q2.y() / q2.z() - q1.y() / q1.z());
    const float proj = du * incx + dv * incy;
    const float rescale = std::sqrt(du * du + dv * dv);
    if (rescale < so.min_rescale || rescale > so.max_rescale) return StereoOutcome::kGeometry;
    if (proj < 0) std::reverse(ks, ks + kWindow);  // the patch runs the other way along the segment
  }

  // Sample the frame along the segment (with the window's margin on both ends), clipped to the
  // image; then slide the 5-sample SSD.
  const float step = static_cast<float>(so.sample_step);
  const int n_pos = std::min(kMaxSamples - 2 * kHalf, static_cast<int>(len / step) + 1);
  float vals[kMaxSamples];
  bool ok[kMaxSamples];
  const float* fimg = frame.image[0].ptr<float>();
  const int fstride = static_cast<int>(frame.image[0].step1());
  for (int i = 0; i < n_pos + 2 * kHalf; ++i) {
    const float s = (i - kHalf) * step;
    const float u = u_far + incx * s, v = v_far + incy * s;
    ok[i] = u >= kStereoBorder && v >= kStereoBorder && u <= W - 1 - kStereoBorder && v <= H - 1 - kStereoBorder;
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
  const float sampling = static_cast<float>(subpixel ? so.sampling_var_subpixel : so.sampling_var_integer) * step * step;
  const float geometric = static_cast<float>(so.geometric_line_var) * g2 / g_along2;
  const float grad_along_mean = grad_along_sum / (kWindow - 1);
  const float sigma_i2 = static_cast<float>(so.camera_pixel_noise * so.camera_pixel_noise);
  const float photometric = static_cast<float>(so.photometric_factor) * sigma_i2 / (grad_along_mean + 1e-6f);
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
  for (int idx : candidates_) {
    const int x = idx % K_.width, y = idx / K_.width;
    DepthHypothesis& d = h_[idx];
    double lo, hi, prior;
    if (d.valid) {
      const double sd = std::sqrt(static_cast<double>(d.var));
      lo = std::max(o_.stereo.min_idepth, d.idepth - o_.stereo.search_sigmas * sd);
      hi = std::min(o_.stereo.max_idepth, d.idepth + o_.stereo.search_sigmas * sd);
      prior = d.idepth;
    } else {
      lo = o_.stereo.min_idepth, hi = o_.stereo.max_idepth, prior = lo;
    }
    float z, var_z;
    const StereoOutcome r = LineStereo(keyframe, frame, x, y, lo, hi, prior, max_len, &z, &var_z);
    if (r == StereoOutcome::kGeometry) {
      ++st.skipped_geometry;
      continue;
    }
    if (r == StereoOutcome::kFailedMatch) {
      ++st.failed_match;
      if (d.valid) {
        d.validity = static_cast<int16_t>(d.validity - fo.validity_decrement);
        if (d.validity < 0) d.valid = false, ++st.dropped;
      }
      continue;
    }
    if (!d.valid) {
      if (var_z > fo.max_var) {
        ++st.failed_match;
        continue;
      }
      d.idepth = z, d.var = var_z;
      d.validity = static_cast<int16_t>(fo.validity_initial);
      d.valid = true;
      ++st.created;
      continue;
    }
    const float diff = z - d.idepth;
    const double k = fo.consistency_sigmas;
    if (diff * diff > k * k * (var_z + d.var)) {
      // Inconsistent: trust the hypothesis less, drop it when it becomes useless.
      d.var *= static_cast<float>(fo.fail_var_inflation);
      ++st.inconsistent;
      if (d.var > fo.max_var) d.valid = false, ++st.dropped;
      continue;
    }
    d.var *= static_cast<float>(fo.succ_var_inflation);  // prediction: σ² inflated by 1%
    Fuse(&d.idepth, &d.var, z, var_z);
    d.validity = static_cast<int16_t>(std::min(fo.validity_max, d.validity + fo.validity_increment));
    ++st.fused;
  }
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
  auto recip_row = [&](int yy, int di) { return &recip[(static_cast<size_t>(yy % ring) * n_d2 + di) * W]; };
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
  // Integral images of count and inverse-variance weighted inverse depth.
  cv::Mat cnt(H + 1, W + 1, CV_64F, cv::Scalar(0)), sw(H + 1, W + 1, CV_64F, cv::Scalar(0)),
      swd(H + 1, W + 1, CV_64F, cv::Scalar(0));
  for (int y = 0; y < H; ++y) {
    double rc = 0, rw = 0, rwd = 0;
    for (int x = 0; x < W; ++x) {
      const DepthHypothesis& d = h_[y * W + x];
      if (d.valid) {
        const double w = 1.0 / d.var;
        rc += 1, rw += w, rwd += w * d.idepth;
      }
      cnt.at<double>(y + 1, x + 1) = cnt.at<double>(y, x + 1) + rc;
      sw.at<double>(y + 1, x + 1) = sw.at<double>(y, x + 1) + rw;
      swd.at<double>(y + 1, x + 1) = swd.at<double>(y, x + 1) + rwd;
    }
  }
  auto box = [&](const cv::Mat& I, int x0, int y0, int x1, int y1) {
    return I.at<double>(y1 + 1, x1 + 1) - I.at<double>(y0, x1 + 1) - I.at<double>(y1 + 1, x0) + I.at<double>(y0, x0);
  };
  const float g2min = static_cast<float>(ro.hole_fill_min_grad * ro.hole_fill_min_grad);
  int filled = 0;
  for (int y = r; y < H - r; ++y) {
    const float* g = keyframe.igg[0].ptr<float>(y);
    for (int x = r; x < W - r; ++x) {
      DepthHypothesis& d = h_[y * W + x];
      if (d.valid || g[4 * x + 3] < g2min) continue;
      const double n = box(cnt, x - r, y - r, x + r, y + r);
      if (n < ro.hole_fill_min_neighbours) continue;
      const double id = box(swd, x - r, y - r, x + r, y + r) / box(sw, x - r, y - r, x + r, y + r);
      d.idepth = d.idepth_smoothed = static_cast<float>(id);
      d.var = d.var_smoothed = static_cast<float>(o_.filter.random_init_var);
      d.validity = 0;
      d.valid = true;
      ++filled;
    }
  }
  return filled;
}

DepthMap DepthMap::FromImages(const Intrinsics& K, const LsdOptions& options, const cv::Mat& idepth,
                              const cv::Mat& var) {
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
                             const ImagePyramid& new_kf, const SE3& T_new_old, PropagationStats* stats) {
  DepthMap out(old_map.K_, old_map.o_);
  PropagationStats st;
  const Intrinsics& K = old_map.K_;
  const KeyframeOptions& ko = old_map.o_.keyframe;
  const Eigen::Matrix3f R = T_new_old.rotation().cast<float>();
  const Eigen::Vector3f t = T_new_old.translation().cast<float>();
  const float fx = static_cast<float>(K.fx), fy = static_cast<float>(K.fy);
  const float cx = static_cast<float>(K.cx), cy = static_cast<float>(K.cy);
  const float k2 = static_cast<float>(ko.propagation_occlusion_sigmas * ko.propagation_occlusion_sigmas);
  const float min_grad2 = static_cast<float>(ko.propagation_min_grad * ko.propagation_min_grad);
  const int W = K.width, H = K.height;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const DepthHypothesis& s = old_map.h_[y * W + x];
      if (!s.valid) continue;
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
      // keyframe, and such stale depths piled up (trailsim slope 640x480: pixels > 30% off grew
      // from 6% to 42% over 600 frames). Hole filling re-creates flat pixels from their neighbours.
      if (new_kf.igg[0].at<cv::Vec4f>(v, u)[3] < min_grad2) {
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
      const float var_new = s.var * ratio * ratio * ratio * ratio;  // (d_new/d_old)⁴ (algorithms.md)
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
  out.SetKeyframeImage(new_kf);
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

}  // namespace trailscope::lsd
