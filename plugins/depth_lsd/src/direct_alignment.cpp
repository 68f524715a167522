#include "trailscope/depth_lsd/direct_alignment.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace trailscope::depth_lsd {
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

inline double HuberWeight(double rn, double k) {
  return std::abs(rn) <= k ? 1.0 : k / std::abs(rn);
}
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

inline bool SamplePhotometric(const ReferencePoint& p, const Eigen::Matrix3f& sR,
                              const Eigen::Vector3f& t, const LevelImage& igg, float fx, float fy,
                              float cx, float cy, float border, float sigma_i2,
                              PhotometricSample* out) {
  const Eigen::Vector3f q = sR * Eigen::Vector3f(p.x, p.y, p.z) + t;
  if (q.z() <= kMinProjectionDepth) return false;
  const float iz = 1.f / q.z();
  const float u = fx * q.x() * iz + cx, v = fy * q.y() * iz + cy;
  if (!(u >= border && v >= border && u < igg.cols - 1 - border && v < igg.rows - 1 - border))
    return false;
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

// Generic coarse-to-fine LM. Eval(level, pose, stats) computes the residuals at `pose` (kept by the
// caller's workspace) and returns false when there are too few; Build(eq) forms the normal
// equations of the residuals last evaluated. They are only built for accepted poses (a rejected
// step costs one residual pass, as in LSD-SLAM). Apply(delta, pose) returns exp(delta)·pose.
template <int N, class Pose, class Eval, class Build, class Apply>
std::string RunLm(const TrackerOptions& o, int coarsest, int finest, Pose* pose, Eval eval,
                  Build build, Apply apply, AlignmentStats* final_stats,
                  std::array<int, kPyramidLevels>* its) {
  std::string reason = "converged";
  for (int level = coarsest; level >= finest; --level) {
    NormalEquations<N> eq;
    AlignmentStats st;
    if (!eval(level, *pose, &st)) {
      *final_stats = st;
      return "too few residuals on level " + std::to_string(level);
    }
    build(&eq);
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
      AlignmentStats st_new;
      const bool ok = eval(level, candidate, &st_new);
      if (ok && st_new.error < st.error) {
        const double ratio = st_new.error / std::max(st.error, 1e-30);
        *pose = candidate;
        st = st_new;
        lambda *= o.lambda_success_factor;
        failures = 0;
        if (ratio > o.convergence_ratio || delta.norm() < o.min_step_norm) break;
        build(&eq);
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

// Residual buffers of one SE(3) evaluation, structure of arrays (what LSD-SLAM calls its warped
// buffers): per used point the six Jacobian entries, the residual and the Huber·variance weight.
// Padded with zero-weight entries to a multiple of kLanes so the accumulation has no tail.
constexpr int kLanes = 4;
struct Se3Buffers {
  std::array<std::vector<float>, 6> J;
  std::vector<float> r, w;
  int n = 0;
  // Scratch of the passes: per reference point the projection (u, v), 1/z, R·p and an inside
  // flag; per used point the sampled gradient (times f), residual, R·p, 1/z, σ², 1/d and cost.
  std::vector<float> u, v, iz, rpx, rpy, rpz;
  std::vector<float> inside;  // 1 = projects inside the image, 0 = not
  std::vector<float> gx, gy, c_iz, c_rpx, c_rpy, c_rpz, c_var, c_z, cost, good;
  void Reserve(size_t m) {
    m += kLanes;
    for (auto& j : J) j.resize(m);
    r.resize(m), w.resize(m);
    for (auto* a : {&u, &v, &iz, &rpx, &rpy, &rpz, &gx, &gy, &c_iz, &c_rpx, &c_rpy, &c_rpz, &c_var,
                    &c_z, &cost, &good, &inside})
      a->resize(m);
  }
};

struct WarpParams {
  float r00, r01, r02, r10, r11, r12, r20, r21, r22, tx, ty, tz, fx, fy, cx, cy, border, umax, vmax;
};

// Pass 1 of an SE(3) evaluation: q = R·p + t and its projection for every reference point, with
// an inside flag (in front of the camera, inside the sampled border). Branch-free, vectorises.
void WarpPoints(const WarpParams& w, const float* X, const float* Y, const float* Z, int m,
                Se3Buffers* buf) {
  float* U = buf->u.data();
  float* V = buf->v.data();
  float* IZ = buf->iz.data();
  float* PX = buf->rpx.data();
  float* PY = buf->rpy.data();
  float* PZ = buf->rpz.data();
  float* IN = buf->inside.data();
  const float r00 = w.r00, r01 = w.r01, r02 = w.r02, r10 = w.r10, r11 = w.r11, r12 = w.r12,
              r20 = w.r20, r21 = w.r21, r22 = w.r22, tx = w.tx, ty = w.ty, tz = w.tz, fx = w.fx,
              fy = w.fy, cx = w.cx, cy = w.cy, border = w.border, umax = w.umax, vmax = w.vmax;
  // (ivdep: the buffers never overlap; with restrict on this many pointers GCC 12 gives up.)
#pragma GCC ivdep
  for (int i = 0; i < m; ++i) {
    const float rpx = r00 * X[i] + r01 * Y[i] + r02 * Z[i];  // R·p = q − t
    const float rpy = r10 * X[i] + r11 * Y[i] + r12 * Z[i];
    const float rpz = r20 * X[i] + r21 * Y[i] + r22 * Z[i];
    const float qz = rpz + tz;
    const float iz = 1.f / qz;
    const float u = fx * (rpx + tx) * iz + cx, v = fy * (rpy + ty) * iz + cy;
    PX[i] = rpx, PY[i] = rpy, PZ[i] = rpz, IZ[i] = iz, U[i] = u, V[i] = v;
    const bool ok =
        (qz > kMinProjectionDepth) & (u >= border) & (v >= border) & (u < umax) & (v < vmax);
    IN[i] = ok ? 1.f : 0.f;
  }
}

// Pass 3: per used point (compacted by pass 2) the photometric Jacobian, the variance weight
// 1/(σ_I² + σ_d²·(∂r/∂d)²), the Huber weight and cost, and the good flag. Branch-free, vectorises.
// Pads the buffers with zero-weight entries up to the next multiple of kLanes.
void WeighResiduals(float tx, float ty, float tz, float sigma_i2, float k, float good_t,
                    float max_abs, int n, Se3Buffers* buf) {
  const float* GX = buf->gx.data();
  const float* GY = buf->gy.data();
  const float* IZ = buf->c_iz.data();
  const float* PX = buf->c_rpx.data();
  const float* PY = buf->c_rpy.data();
  const float* PZ = buf->c_rpz.data();
  const float* VAR = buf->c_var.data();
  const float* ZR = buf->c_z.data();
  float* Rb = buf->r.data();
  float* J0 = buf->J[0].data();
  float* J1 = buf->J[1].data();
  float* J2 = buf->J[2].data();
  float* J3 = buf->J[3].data();
  float* J4 = buf->J[4].data();
  float* J5 = buf->J[5].data();
  float* Wb = buf->w.data();
  float* Cb = buf->cost.data();
  float* Gb = buf->good.data();
#pragma GCC ivdep
  for (int i = 0; i < n; ++i) {
    const float iz = IZ[i], gxf = GX[i], gyf = GY[i];
    const float qx = PX[i] + tx, qy = PY[i] + ty, qz = PZ[i] + tz;
    const float jx = gxf * iz, jy = gyf * iz, jz = -(gxf * qx + gyf * qy) * iz * iz;
    // ∂q/∂d = −(q − t)/d for the reference inverse depth d (algorithms.md weight); 1/d = z.
    const float drdd = -(jx * PX[i] + jy * PY[i] + jz * PZ[i]) * ZR[i];
    const float w = 1.f / (sigma_i2 + VAR[i] * drdd * drdd);
    const float ar = std::abs(Rb[i]);
    const float arn = ar * std::sqrt(w);
    Gb[i] = (arn <= good_t) & (ar <= max_abs) ? 1.f : 0.f;
    const bool in = arn <= k;
    Cb[i] = in ? arn * arn : 2.f * k * arn - k * k;
    J0[i] = jx, J1[i] = jy, J2[i] = jz;
    J3[i] = qy * jz - qz * jy;  // q × Jq (Jq·(−[q]x))
    J4[i] = qz * jx - qx * jz;
    J5[i] = qx * jy - qy * jx;
    Wb[i] = in ? w : k / arn * w;
  }
  for (int i = n; i < n + kLanes; ++i) {
    J0[i] = J1[i] = J2[i] = J3[i] = J4[i] = J5[i] = 0.f;
    Rb[i] = Wb[i] = Cb[i] = Gb[i] = 0.f;
  }
}

// H (upper triangle, 21) and b (6) of the buffered residuals: float lanes over blocks of points,
// flushed to double every kBlock points so long sums stay accurate. Written lane-wise so the
// compiler vectorises it (one SSE register per entry).
void AccumulateSe3(const Se3Buffers& buf, NormalEquations<6>* eq) {
  constexpr int kBlock = 256;
  double Hd[21] = {0}, bd[6] = {0};
  const int n = (buf.n + kLanes - 1) / kLanes * kLanes;
  const float* J[6];
  for (int i = 0; i < 6; ++i) J[i] = buf.J[i].data();
  const float* R = buf.r.data();
  const float* W = buf.w.data();
  for (int b0 = 0; b0 < n; b0 += kBlock) {
    const int b1 = std::min(n, b0 + kBlock);
    float Hf[21][kLanes] = {}, bf[6][kLanes] = {};
    for (int p = b0; p < b1; p += kLanes) {
      float j[6][kLanes], wj[6][kLanes];
      for (int l = 0; l < kLanes; ++l) {
        for (int i = 0; i < 6; ++i) j[i][l] = J[i][p + l], wj[i][l] = W[p + l] * J[i][p + l];
      }
      for (int i = 0; i < 6; ++i)
        for (int l = 0; l < kLanes; ++l) bf[i][l] += wj[i][l] * R[p + l];
      int k = 0;
      for (int i = 0; i < 6; ++i)
        for (int c = i; c < 6; ++c, ++k)
          for (int l = 0; l < kLanes; ++l) Hf[k][l] += wj[i][l] * j[c][l];
    }
    for (int k = 0; k < 21; ++k)
      for (int l = 0; l < kLanes; ++l) Hd[k] += Hf[k][l];
    for (int i = 0; i < 6; ++i)
      for (int l = 0; l < kLanes; ++l) bd[i] += bf[i][l];
  }
  int kk = 0;
  for (int i = 0; i < 6; ++i) {
    eq->b(i) = bd[i];
    for (int c = i; c < 6; ++c) eq->H(i, c) = eq->H(c, i) = Hd[kk++];
  }
}

}  // namespace

SE3AlignmentResult AlignSE3(const TrackingReference& ref, const ImagePyramid& frame,
                            const SE3& init, const TrackerOptions& o, double camera_pixel_noise) {
  SE3AlignmentResult res;
  res.T_frame_ref = init;
  const float sigma_i2 = static_cast<float>(camera_pixel_noise * camera_pixel_noise);
  const float k = static_cast<float>(o.huber_threshold),
              good_t = static_cast<float>(o.good_residual_threshold);
  const float max_abs = static_cast<float>(o.max_abs_residual);
  const float border = static_cast<float>(o.border);
  Se3Buffers buf;
  size_t max_pts = 0;
  for (int l = o.finest_level; l <= o.coarsest_level; ++l)
    max_pts = std::max(max_pts, ref.points[l].size());
  buf.Reserve(max_pts);
  auto eval = [&](int level, const SE3& T, AlignmentStats* st) {
    const PinholeCamera Kl = AtLevel(ref.K, level);
    const float fx = static_cast<float>(Kl.fx), fy = static_cast<float>(Kl.fy);
    const float cx = static_cast<float>(Kl.cx), cy = static_cast<float>(Kl.cy);
    const Eigen::Matrix3f Rm = T.rotation().cast<float>();
    const Eigen::Vector3f tv = T.translation().cast<float>();
    const float r00 = Rm(0, 0), r01 = Rm(0, 1), r02 = Rm(0, 2), r10 = Rm(1, 0), r11 = Rm(1, 1),
                r12 = Rm(1, 2), r20 = Rm(2, 0), r21 = Rm(2, 1), r22 = Rm(2, 2), tx = tv.x(),
                ty = tv.y(), tz = tv.z();
    const LevelImage igg(frame.igg[level]);
    const float umax = igg.cols - 1 - border, vmax = igg.rows - 1 - border;
    const ReferencePointArrays& pa = ref.arrays[level];
    const int m = static_cast<int>(pa.size());
    st->total = m;
    // Pass 1 (vectorised): warp and project every point, flag the ones inside the image.
    const WarpParams wp{r00, r01, r02, r10, r11, r12, r20,    r21,  r22, tx,
                        ty,  tz,  fx,  fy,  cx,  cy,  border, umax, vmax};
    WarpPoints(wp, pa.x.data(), pa.y.data(), pa.z.data(), m, &buf);
    // Pass 2 (gathers): sample image and gradient at the inside points, compacted.
    int n = 0;
    {
      const float* I0 = pa.intensity.data();
      for (int i = 0; i < m; ++i) {
        if (buf.inside[i] == 0.f) continue;
        float s[4];
        SampleBilinear4(igg.data, igg.stride, buf.u[i], buf.v[i], s);
        buf.gx[n] = s[1] * fx, buf.gy[n] = s[2] * fy;
        buf.r[n] = s[0] - I0[i];
        buf.c_iz[n] = buf.iz[i];
        buf.c_rpx[n] = buf.rpx[i], buf.c_rpy[n] = buf.rpy[i], buf.c_rpz[n] = buf.rpz[i];
        buf.c_var[n] = pa.var[i], buf.c_z[n] = pa.z[i];
        ++n;
      }
    }
    // Pass 3 (vectorised): Jacobian, variance weight, Huber weight and cost of the used points.
    WeighResiduals(tx, ty, tz, sigma_i2, k, good_t, max_abs, n, &buf);
    // Robust cost: float lanes over blocks, flushed to double; good count (exact in float).
    double cost = 0;
    int good = 0;
    for (int b0 = 0; b0 < n; b0 += 256) {
      const int b1 = std::min(n + kLanes - 1, b0 + 256) / kLanes * kLanes;
      float c[kLanes] = {}, g[kLanes] = {};
      for (int p = b0; p < b1; p += kLanes)
        for (int l = 0; l < kLanes; ++l) c[l] += buf.cost[p + l], g[l] += buf.good[p + l];
      for (int l = 0; l < kLanes; ++l) cost += c[l], good += static_cast<int>(g[l]);
    }
    buf.n = n;
    st->used = n;
    st->good = good;
    st->bad = n - good;
    st->error = n > 0 ? cost / n : 0.0;
    return n >= 6 * kMinResidualsPerDof;
  };
  auto build = [&](NormalEquations<6>* eq) { AccumulateSe3(buf, eq); };
  auto apply = [](const Eigen::Matrix<double, 6, 1>& d, const SE3& T) { return SE3::Exp(d) * T; };
  res.reason = RunLm<6>(o, o.coarsest_level, o.finest_level, &res.T_frame_ref, eval, build, apply,
                        &res.stats, &res.iterations);
  const PinholeCamera Kf = AtLevel(ref.K, o.finest_level);
  res.finest_level_pixels = Kf.width * Kf.height;
  const double good_per_pixel = static_cast<double>(res.stats.good) / res.finest_level_pixels;
  if (res.reason.rfind("too few", 0) == 0 || res.reason.rfind("singular", 0) == 0) {
    res.good = false;
  } else if (res.stats.good_ratio() <= o.min_good_ratio) {
    res.good = false;
    res.reason = "good/(good+bad) = " + std::to_string(res.stats.good_ratio()) +
                 " <= " + std::to_string(o.min_good_ratio);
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
  // Residual rows of the last evaluation (photometric and inverse-depth), built into normal
  // equations only for accepted poses.
  struct Row {
    Eigen::Matrix<double, 7, 1> J;
    double r, hw;
  };
  std::vector<Row> rows;
  auto eval = [&](int level, const Sim3& S, AlignmentStats* st) {
    rows.clear();
    const PinholeCamera Kl = AtLevel(target.K, level);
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
      if (!SamplePhotometric(p, sR, t, igg, fx, fy, cx, cy, static_cast<float>(o.border), sigma_i2,
                             &s))
        continue;
      ++st->used;
      const double rn = s.r * std::sqrt(s.w);
      if (std::abs(rn) <= good_t && std::abs(s.r) <= o.max_abs_residual)
        ++st->good;
      else
        ++st->bad;
      double hw = HuberWeight(rn, k) * s.w;
      cost += HuberCost(rn, k);
      Eigen::Matrix<double, 7, 1> J;
      const Eigen::Vector3d Jq = s.Jq.cast<double>(), q = s.q.cast<double>();
      J.head<3>() = Jq;
      J.segment<3>(3) = q.cross(Jq);
      J(6) = Jq.dot(q);
      rows.push_back({J, static_cast<double>(s.r), hw});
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
      rows.push_back({J, rd, hw});
      ++n_depth;
    }
    st->error = st->used > 0 ? cost / st->used : 0.0;
    res.depth_residuals = n_depth;
    return st->used >= 7 * kMinResidualsPerDof;
  };
  auto build = [&](NormalEquations<7>* eq) {
    eq->H.setZero(), eq->b.setZero();
    for (const Row& row : rows) {
      eq->H.noalias() += (row.hw * row.J) * row.J.transpose();
      eq->b.noalias() += (row.hw * row.r) * row.J;
    }
  };
  auto apply = [](const Eigen::Matrix<double, 7, 1>& d, const Sim3& S) { return Sim3::Exp(d) * S; };
  res.reason = RunLm<7>(o, g.coarsest_level, g.finest_level, &res.S_target_source, eval, build,
                        apply, &res.stats, &res.iterations);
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

}  // namespace trailscope::depth_lsd
