#include "depth_lsd/direct_alignment.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>

namespace trailscope::lsd {
namespace {

// A level needs at least this many residuals per degree of freedom to be solved.
constexpr int kMinResidualsPerDof = 3;
// Points closer than this to the camera plane (keyframe units) are not projected.
constexpr float kMinProjectionDepth = 1e-3f;

template <int N>
struct NormalEquations {
  Eigen::Matrix<double, N, N> H = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> b = Eigen::Matrix<double, N, 1>::Zero();
};

inline double HuberWeight(double rn, double k) { return std::abs(rn) <= k ? 1.0 : k / std::abs(rn); }
inline double HuberCost(double rn, double k) {
  const double a = std::abs(rn);
  return a <= k ? rn * rn : 2.0 * k * a - k * k;
}

// Photometric residual of one point at pose (R, t[, s]) on a level. Returns false when the point
// does not project into the image. J3 is ∂r/∂q (the warped point); q the warped point.
struct PhotometricSample {
  float r, w;  // residual and its variance weight
  Eigen::Vector3f Jq, q;
};

struct LevelImage {
  const float* data;
  int stride, cols, rows;
  explicit LevelImage(const cv::Mat& m)
      : data(m.ptr<float>()), stride(static_cast<int>(m.step1())), cols(m.cols), rows(m.rows) {}
};

inline bool SamplePhotometric(const ReferencePoint& p, const Eigen::Matrix3f& sR, const Eigen::Vector3f& t,
                              const LevelImage& igg, float fx, float fy, float cx, float cy, float border,
                              float sigma_i2, PhotometricSample* out) {
  const Eigen::Vector3f q = sR * Eigen::Vector3f(p.x, p.y, p.z) + t;
  if (q.z() <= kMinProjectionDepth) return false;
  const float iz = 1.f / q.z();
  const float u = fx * q.x() * iz + cx, v = fy * q.y() * iz + cy;
  if (!(u >= border && v >= border && u < igg.cols - 1 - border && v < igg.rows - 1 - border)) return false;
  float s[4];
  SampleBilinear4(igg.data, igg.stride, u, v, s);
  const float gxf = s[1] * fx, gyf = s[2] * fy;
  out->Jq = Eigen::Vector3f(gxf * iz, gyf * iz, -(gxf * q.x() + gyf * q.y()) * iz * iz);
  out->q = q;
  out->r = s[0] - p.intensity;
  // ∂q/∂d = −(q − t)/d for the reference inverse depth d (algorithms.md weight).
  const float drdd = -out->Jq.dot(q - t) / p.idepth;
  out->w = 1.f / (sigma_i2 + p.var * drdd * drdd);
  return true;
}

// Generic coarse-to-fine LM. Eval(level, pose, eq, stats) fills normal equations, returns false
// when too few residuals. Apply(delta, pose) returns exp(delta)·pose.
template <int N, class Pose, class Eval, class Apply>
std::string RunLm(const TrackerOptions& o, int coarsest, int finest, Pose* pose, Eval eval, Apply apply,
                  AlignmentStats* final_stats, std::array<int, kPyramidLevels>* its) {
  std::string reason = "converged";
  for (int level = coarsest; level >= finest; --level) {
    NormalEquations<N> eq;
    AlignmentStats st;
    if (!eval(level, *pose, &eq, &st)) {
      *final_stats = st;
      return "too few residuals on level " + std::to_string(level);
    }
    double lambda = o.lambda_initial;
    int it = 0, failures = 0;
    while (it < o.max_iterations[level]) {
      Eigen::Matrix<double, N, N> A = eq.H;
      for (int i = 0; i < N; ++i) A(i, i) *= 1.0 + lambda;
      const Eigen::Matrix<double, N, 1> delta = -A.ldlt().solve(eq.b);
      ++it;
      if (!delta.allFinite()) {
        reason = "singular system on level " + std::to_string(level);
        break;
      }
      const Pose candidate = apply(delta, *pose);
      NormalEquations<N> eq_new;
      AlignmentStats st_new;
      const bool ok = eval(level, candidate, &eq_new, &st_new);
      if (ok && st_new.error < st.error) {
        const double ratio = st_new.error / std::max(st.error, 1e-30);
        *pose = candidate;
        eq = eq_new, st = st_new;
        lambda *= o.lambda_success_factor;
        failures = 0;
        if (ratio > o.convergence_ratio || delta.norm() < o.min_step_norm) break;
      } else {
        lambda = lambda == 0.0 ? o.lambda_min_after_failure : lambda * o.lambda_failure_factor;
        if (delta.norm() < o.min_step_norm || ++failures >= o.max_consecutive_failures) break;
      }
    }
    (*its)[level] = it;
    *final_stats = st;
  }
  return reason;
}

}  // namespace

SE3AlignmentResult AlignSE3(const TrackingReference& ref, const ImagePyramid& frame, const SE3& init,
                            const TrackerOptions& o, double camera_pixel_noise) {
  SE3AlignmentResult res;
  res.T_frame_ref = init;
  const float sigma_i2 = static_cast<float>(camera_pixel_noise * camera_pixel_noise);
  const double k = o.huber_threshold, good_t = o.good_residual_threshold;
  auto eval = [&](int level, const SE3& T, NormalEquations<6>* eq, AlignmentStats* st) {
    const Intrinsics Kl = ref.K.AtLevel(level);
    const float fx = static_cast<float>(Kl.fx), fy = static_cast<float>(Kl.fy);
    const float cx = static_cast<float>(Kl.cx), cy = static_cast<float>(Kl.cy);
    const Eigen::Matrix3f R = T.rotation().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    const LevelImage igg(frame.igg[level]);
    const auto& pts = ref.points[level];
    st->total = static_cast<int>(pts.size());
    double cost = 0;
    // Accumulate in float blocks, flushed to double, so long sums stay accurate.
    // Upper triangle of H (21 entries) and b, in float blocks flushed to double.
    float Hf[21] = {0}, bf[6] = {0};
    double Hd[21] = {0}, bd[6] = {0};
    int block = 0;
    PhotometricSample s;
    for (const ReferencePoint& p : pts) {
      if (!SamplePhotometric(p, R, t, igg, fx, fy, cx, cy, static_cast<float>(o.border), sigma_i2, &s)) continue;
      ++st->used;
      const double rn = s.r * std::sqrt(s.w);
      if (std::abs(rn) <= good_t && std::abs(s.r) <= o.max_abs_residual) ++st->good; else ++st->bad;
      const float hw = static_cast<float>(HuberWeight(rn, k)) * s.w;
      cost += HuberCost(rn, k);
      const Eigen::Vector3f Jr = s.q.cross(s.Jq);  // Jq·(−[q]x) = q × Jq
      const float J[6] = {s.Jq.x(), s.Jq.y(), s.Jq.z(), Jr.x(), Jr.y(), Jr.z()};
      int k = 0;
      for (int i = 0; i < 6; ++i) {
        const float wi = hw * J[i];
        bf[i] += wi * s.r;
        for (int j = i; j < 6; ++j) Hf[k++] += wi * J[j];
      }
      if (++block == 256) {
        for (int i = 0; i < 21; ++i) Hd[i] += Hf[i], Hf[i] = 0;
        for (int i = 0; i < 6; ++i) bd[i] += bf[i], bf[i] = 0;
        block = 0;
      }
    }
    for (int i = 0; i < 21; ++i) Hd[i] += Hf[i];
    for (int i = 0; i < 6; ++i) bd[i] += bf[i];
    int kk = 0;
    for (int i = 0; i < 6; ++i) {
      eq->b(i) = bd[i];
      for (int j = i; j < 6; ++j) eq->H(i, j) = eq->H(j, i) = Hd[kk++];
    }
    st->error = st->used > 0 ? cost / st->used : 0.0;
    return st->used >= 6 * kMinResidualsPerDof;
  };
  auto apply = [](const Eigen::Matrix<double, 6, 1>& d, const SE3& T) { return SE3::Exp(d) * T; };
  res.reason = RunLm<6>(o, o.coarsest_level, o.finest_level, &res.T_frame_ref, eval, apply, &res.stats,
                        &res.iterations);
  const Intrinsics Kf = ref.K.AtLevel(o.finest_level);
  res.finest_level_pixels = Kf.width * Kf.height;
  const double good_per_pixel = static_cast<double>(res.stats.good) / res.finest_level_pixels;
  if (res.reason.rfind("too few", 0) == 0 || res.reason.rfind("singular", 0) == 0) {
    res.good = false;
  } else if (res.stats.good_ratio() <= o.min_good_ratio) {
    res.good = false;
    res.reason = "good/(good+bad) = " + std::to_string(res.stats.good_ratio()) + " <= " +
                 std::to_string(o.min_good_ratio);
  } else if (good_per_pixel < o.min_good_per_pixel) {
    res.good = false;
    res.reason = "too few good pixels: " + std::to_string(res.stats.good);
  } else {
    res.good = true;
  }
  return res;
}

Sim3AlignmentResult AlignSim3(const TrackingReference& source, const TrackingReference& target,
                              const Sim3& init, const TrackerOptions& o, const GraphOptions& g,
                              double camera_pixel_noise) {
  Sim3AlignmentResult res;
  res.S_target_source = init;
  const float sigma_i2 = static_cast<float>(camera_pixel_noise * camera_pixel_noise);
  const double k = o.huber_threshold, good_t = o.good_residual_threshold;
  auto eval = [&](int level, const Sim3& S, NormalEquations<7>* eq, AlignmentStats* st) {
    const Intrinsics Kl = target.K.AtLevel(level);
    const float fx = static_cast<float>(Kl.fx), fy = static_cast<float>(Kl.fy);
    const float cx = static_cast<float>(Kl.cx), cy = static_cast<float>(Kl.cy);
    const float sc = static_cast<float>(S.scale());
    const Eigen::Matrix3f sR = (S.scale() * S.rotation()).cast<float>();
    const Eigen::Vector3f t = S.translation().cast<float>();
    const LevelImage igg(target.igg[level]);
    const cv::Mat& tid = target.idepth[level];
    const cv::Mat& tvar = target.var[level];
    const auto& pts = source.points[level];
    st->total = static_cast<int>(pts.size());
    double cost = 0;
    int n_depth = 0;
    PhotometricSample s;
    for (const ReferencePoint& p : pts) {
      if (!SamplePhotometric(p, sR, t, igg, fx, fy, cx, cy, static_cast<float>(o.border), sigma_i2, &s)) continue;
      ++st->used;
      const double rn = s.r * std::sqrt(s.w);
      if (std::abs(rn) <= good_t && std::abs(s.r) <= o.max_abs_residual) ++st->good; else ++st->bad;
      double hw = HuberWeight(rn, k) * s.w;
      cost += HuberCost(rn, k);
      Eigen::Matrix<double, 7, 1> J;
      const Eigen::Vector3d Jq = s.Jq.cast<double>(), q = s.q.cast<double>();
      J.head<3>() = Jq;
      J.segment<3>(3) = q.cross(Jq);
      J(6) = Jq.dot(q);
      eq->H.noalias() += (hw * J) * J.transpose();
      eq->b.noalias() += (hw * s.r) * J;
      // Inverse-depth residual against the target's depth at the nearest pixel (ECCV14 eq. 14).
      const int u = static_cast<int>(std::lround(fx * q.x() / q.z() + cx));
      const int v = static_cast<int>(std::lround(fy * q.y() / q.z() + cy));
      const float dt = tid.at<float>(v, u);
      if (std::isnan(dt) || g.depth_residual_weight <= 0) continue;
      const double iz = 1.0 / q.z();
      const double rd = iz - dt;
      const double ratio = iz / (p.idepth / sc);  // ≈ 1 unless rotated strongly
      const double var_src = p.var / (sc * sc) * ratio * ratio * ratio * ratio;
      const double wd = 1.0 / (tvar.at<float>(v, u) + var_src);
      const double rdn = rd * std::sqrt(wd);
      hw = g.depth_residual_weight * HuberWeight(rdn, k) * wd;
      cost += g.depth_residual_weight * HuberCost(rdn, k);
      const Eigen::Vector3d Jd(0, 0, -iz * iz);
      J.head<3>() = Jd;
      J.segment<3>(3) = q.cross(Jd);
      J(6) = Jd.dot(q);
      eq->H.noalias() += (hw * J) * J.transpose();
      eq->b.noalias() += (hw * rd) * J;
      ++n_depth;
    }
    st->error = st->used > 0 ? cost / st->used : 0.0;
    res.depth_residuals = n_depth;
    return st->used >= 7 * kMinResidualsPerDof;
  };
  auto apply = [](const Eigen::Matrix<double, 7, 1>& d, const Sim3& S) { return Sim3::Exp(d) * S; };
  res.reason = RunLm<7>(o, g.coarsest_level, g.finest_level, &res.S_target_source, eval, apply, &res.stats,
                        &res.iterations);
  if (res.reason.rfind("too few", 0) == 0 || res.reason.rfind("singular", 0) == 0) {
    res.good = false;
  } else if (res.stats.good_ratio() <= g.min_good_ratio) {
    res.good = false;
    res.reason = "good/(good+bad) = " + std::to_string(res.stats.good_ratio());
  } else {
    res.good = true;
  }
  return res;
}

}  // namespace trailscope::lsd
