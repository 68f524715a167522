// Diagnostics of depth_lsd's depth maps on trailsim sequences (not a test; reads ground truth only
// to score). Modes:
//   depth_lsd_diag gtpose SEQ KF N [random|none] [OUTPNG]
//       keyframe = frame KF, N depth updates from frames KF+1.. with GROUND-TRUTH poses (keyframe
//       units: mean ground-truth idepth of the candidates = 1): isolates stereo + filter from
//       tracking. Prints per-update counters and errors, then a breakdown of the final map.
//   depth_lsd_diag slam SEQ FRAMES [random|two_view]
//       full LsdSlam; per keyframe: error at the first and last revision (per-keyframe median
//       scale), bias by depth bin, coverage.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "trailscope/depth_lsd/depth_map.h"
#include "trailscope/depth_lsd/lsd_slam.h"
#include "trailscope/depth_lsd/two_view_init.h"
#include "trailscope/eval/absolute_trajectory_error.h"
#include "trailscope/trailsim/sequence_reader.h"

namespace lsd = trailscope::depth_lsd;
namespace sim = trailscope::trailsim;

namespace {

cv::Mat Grey(const sim::SequenceReader& s, int i) {
  cv::Mat g;
  cv::cvtColor(s.load_bgr(i), g, cv::COLOR_BGR2GRAY);
  return g;
}

double Med(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}
double Pct(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * v.size()));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

trailscope::PinholeCamera K(const sim::SequenceReader& s) {
  trailscope::PinholeCamera k;
  k.fx = s.camera().fx, k.fy = s.camera().fy, k.cx = s.camera().cx, k.cy = s.camera().cy;
  k.width = s.camera().width, k.height = s.camera().height;
  return k;
}

// Error summary of an idepth image against a ground-truth idepth image scaled by `gt_scale`
// (gt idepth · gt_scale is compared); gt_scale ≤ 0: per-map median scale.
struct Err {
  int n = 0;
  double scale = 1, med_rel = NAN, p90_rel = NAN, frac_bad = NAN, med_log = NAN;
};
Err Score(const cv::Mat& id, const cv::Mat& gt_id, double gt_scale) {
  std::vector<double> e, g;
  for (int i = 0; i < id.rows * id.cols; ++i) {
    const float a = id.ptr<float>()[i], b = gt_id.ptr<float>()[i];
    if (std::isfinite(a) && a > 0 && b > 0) e.push_back(a), g.push_back(b);
  }
  Err r;
  r.n = static_cast<int>(e.size());
  if (e.empty()) return r;
  if (gt_scale <= 0) {
    std::vector<double> q(e.size());
    for (size_t i = 0; i < e.size(); ++i) q[i] = e[i] / g[i];
    gt_scale = Med(q);
  }
  r.scale = gt_scale;
  std::vector<double> rel(e.size()), lg(e.size());
  int bad = 0;
  for (size_t i = 0; i < e.size(); ++i) {
    const double d_est = 1.0 / e[i], d_gt = 1.0 / (g[i] * gt_scale);
    rel[i] = std::abs(d_est - d_gt) / d_gt;
    lg[i] = std::log(e[i] / (g[i] * gt_scale));
    bad += rel[i] > 0.3;
  }
  r.med_rel = Med(rel), r.p90_rel = Pct(rel, 0.9), r.frac_bad = static_cast<double>(bad) / e.size();
  r.med_log = Med(lg);
  return r;
}

cv::Mat GtIdepth(const cv::Mat& depth_m) {
  cv::Mat g(depth_m.size(), CV_32F);
  for (int i = 0; i < g.rows * g.cols; ++i) {
    const float d = depth_m.ptr<float>()[i];
    g.ptr<float>()[i] = d > 0 ? 1.f / d : 0.f;
  }
  return g;
}

// Breakdown of rel error by a per-pixel key.
template <typename KeyFn>
void Breakdown(const char* name, const cv::Mat& id, const cv::Mat& gt_id, double gt_scale,
               const std::vector<double>& edges, KeyFn key) {
  std::vector<std::vector<double>> rel(edges.size() + 1), lg(edges.size() + 1);
  for (int y = 0; y < id.rows; ++y)
    for (int x = 0; x < id.cols; ++x) {
      const float a = id.at<float>(y, x), b = gt_id.at<float>(y, x);
      if (!(std::isfinite(a) && a > 0 && b > 0)) continue;
      const double k = key(x, y);
      size_t bin = 0;
      while (bin < edges.size() && k >= edges[bin]) ++bin;
      const double d_est = 1.0 / a, d_gt = 1.0 / (b * gt_scale);
      rel[bin].push_back(std::abs(d_est - d_gt) / d_gt);
      lg[bin].push_back(std::log(a / (b * gt_scale)));
    }
  std::printf("  by %s:", name);
  for (size_t i = 0; i < rel.size(); ++i) {
    const std::string lo = i == 0 ? "-inf" : std::to_string(edges[i - 1]).substr(0, 5);
    std::printf("  [%s..) n=%zu rel %.3f bias(log) %+.3f", lo.c_str(), rel[i].size(), Med(rel[i]),
                Med(lg[i]));
  }
  std::printf("\n");
}

void ErrorPng(const std::string& path, const cv::Mat& grey, const cv::Mat& id, const cv::Mat& gt_id,
              double sc) {
  cv::Mat out;
  cv::cvtColor(grey, out, cv::COLOR_GRAY2BGR);
  out *= 0.4;
  for (int y = 0; y < id.rows; ++y)
    for (int x = 0; x < id.cols; ++x) {
      const float a = id.at<float>(y, x), b = gt_id.at<float>(y, x);
      if (!(std::isfinite(a) && a > 0 && b > 0)) continue;
      const double l = std::log(a / (b * sc));  // >0: estimated too near
      const double t = std::clamp(std::abs(l) / 0.3, 0.0, 1.0);
      cv::Vec3b c = l > 0 ? cv::Vec3b(0, static_cast<uchar>(255 * (1 - t)), 255)
                          : cv::Vec3b(255, static_cast<uchar>(255 * (1 - t)), 0);
      if (std::abs(l) < 0.1) c = cv::Vec3b(0, 255, 0);
      out.at<cv::Vec3b>(y, x) = c;
    }
  cv::imwrite(path, out);
}

int GtPose(const std::string& dir, int kf, int n, const std::string& init, const std::string& png) {
  const sim::SequenceReader s(dir);
  const trailscope::PinholeCamera k = K(s);
  lsd::LsdOptions o;
  const cv::Mat kg = Grey(s, kf);
  const lsd::ImagePyramid kp = lsd::BuildPyramid(kg, k);
  lsd::DepthMap dm(k, o);
  dm.SetKeyframeImage(kp);
  const cv::Mat gt = GtIdepth(s.load_depth_m(kf));
  double sum = 0;
  int cnt = 0;
  for (int idx : dm.candidates()) {
    const float g = gt.ptr<float>()[idx];
    if (g > 0) sum += g, ++cnt;
  }
  const double unit = sum / cnt;  // gt idepth in keyframe units = gt / unit
  const cv::Mat gtu = gt / unit;
  std::printf(
      "keyframe %d: %zu candidates (%.1f%% of image), mean gt idepth %.4f 1/m (mean depth unit "
      "%.3f m)\n",
      kf, dm.candidates().size(), 100.0 * dm.candidates().size() / (k.width * k.height), unit,
      1 / unit);
  std::mt19937_64 rng(1);
  if (init == "random") dm.InitializeRandom(&rng);
  const Eigen::Isometry3d Twk = s.pose(kf);
  for (int i = 1; i <= n; ++i) {
    const Eigen::Isometry3d Tfk = s.pose(kf + i).inverse() * Twk;
    const lsd::SE3 T(Eigen::Quaterniond(Tfk.rotation()), Tfk.translation() * unit);
    const lsd::ImagePyramid fp = lsd::BuildPyramid(Grey(s, kf + i), k);
    const lsd::StereoStats st =
        dm.Update(kp, fp, T, (init == "none" && i == 1) ? o.stereo.init_max_epl_length : -1);
    dm.Regularize();
    const Err raw = Score(dm.IdepthImage(false), gtu, 1.0),
              sm = Score(dm.IdepthImage(true), gtu, 1.0);
    const Err ms = Score(dm.IdepthImage(true), gtu, -1);
    std::printf(
        "upd %2d base %.3f: created %5d fused %5d incons %5d dropped %4d failed %5d geom %5d | "
        "valid %5d (%.1f%%) "
        "raw rel %.3f (p90 %.3f, >30%% %.3f, bias %+.3f) smooth rel %.3f | med-scale %.3f rel "
        "%.3f\n",
        i, T.translation().norm(), st.created, st.fused, st.inconsistent, st.dropped,
        st.failed_match, st.skipped_geometry, raw.n, 100.0 * raw.n / (k.width * k.height),
        raw.med_rel, raw.p90_rel, raw.frac_bad, raw.med_log, sm.med_rel, ms.scale, ms.med_rel);
  }
  const cv::Mat idm = dm.IdepthImage(false);
  const cv::Mat gm = kp.igg[0];
  Breakdown("gt depth m", idm, gtu, 1.0, {3, 5, 8, 12, 20, 35},
            [&](int x, int y) { return 1.0 / gt.at<float>(y, x); });
  Breakdown("|grad|", idm, gtu, 1.0, {15, 20, 30, 50, 80},
            [&](int x, int y) { return std::sqrt(gm.at<cv::Vec4f>(y, x)[3]); });
  Breakdown("row", idm, gtu, 1.0, {60, 120, 180, 240, 300, 360, 420},
            [&](int, int y) { return y * 480.0 / k.height; });
  Breakdown("validity", idm, gtu, 1.0, {1, 6, 11, 16, 20},
            [&](int x, int y) { return dm.hypotheses()[y * k.width + x].validity; });
  Breakdown("sqrt var", idm, gtu, 1.0, {0.01, 0.02, 0.05, 0.1, 0.2},
            [&](int x, int y) { return std::sqrt(dm.hypotheses()[y * k.width + x].var); });
  if (!png.empty()) ErrorPng(png, kg, idm, gtu, 1.0);
  return 0;
}

// Two-view initialiser against ground truth: rotation error and translation direction error.
int TwoView(const std::string& dir, int first, bool stereo) {
  const sim::SequenceReader s(dir);
  const trailscope::PinholeCamera k = K(s);
  lsd::LsdOptions o;
  lsd::TwoViewInitializer tv(o.two_view, k, 1);
  tv.SetFirstFrame(Grey(s, first));
  for (int i = first + 1; i < s.size(); ++i) {
    const lsd::TwoViewResult r = tv.AddFrame(Grey(s, i));
    if (r.reason == "waiting for parallax") continue;
    const Eigen::Isometry3d G = s.pose(i).inverse() * s.pose(first);  // T_frame_first
    const Eigen::AngleAxisd dR(G.rotation().transpose() * r.T_frame_first.rotation());
    const double ang = std::acos(std::clamp(
        G.translation().normalized().dot(r.T_frame_first.translation().normalized()), -1.0, 1.0));
    std::string sup;
    for (int c : r.candidate_support) sup += std::to_string(c) + " ";
    std::printf(
        "frame %d: %s inliers %d [%s] parallax %.1f | rot err %.3f deg (gt rot %.3f) | t dir err "
        "%.2f deg\n",
        i, r.reason.c_str(), r.inliers, sup.c_str(), r.median_parallax_px, dR.angle() * 57.2958,
        Eigen::AngleAxisd(G.rotation()).angle() * 57.2958, ang * 57.2958);
    if (stereo) {
      // Semi-dense stereo of the first frame with every candidate (and the truth, scaled to |t| =
      // 1).
      const lsd::ImagePyramid p0 = lsd::BuildPyramid(Grey(s, first), k),
                              p1 = lsd::BuildPyramid(Grey(s, i), k);
      const cv::Mat gt = GtIdepth(s.load_depth_m(first));
      std::vector<lsd::SE3> cs = r.candidates;
      cs.emplace_back(Eigen::Quaterniond(G.rotation()), G.translation().normalized());
      for (size_t c = 0; c < cs.size(); ++c) {
        lsd::DepthMap dm(k, o);
        dm.SetKeyframeImage(p0);
        const lsd::StereoStats st = dm.Update(p0, p1, cs[c], o.stereo.init_max_epl_length);
        const Err e = Score(dm.IdepthImage(false), gt, -1);
        std::printf("   cand %zu%s: created %d failed %d geom %d | rel %.3f\n", c,
                    c + 1 == cs.size() ? " (truth)" : "", st.created, st.failed_match,
                    st.skipped_geometry, e.med_rel);
      }
    }
    if (r.success || r.gave_up) return 0;
  }
  return 1;
}

int Slam(const std::string& dir, int frames, const std::string& init,
         const std::vector<int>& detail) {
  const sim::SequenceReader s(dir);
  const trailscope::PinholeCamera k = K(s);
  lsd::LsdOptions o;
  o.initialization =
      init == "two_view" ? lsd::Initialization::kTwoView : lsd::Initialization::kRandom;
  if (const char* e = std::getenv("LSD_DIAG_GRAD_RADIUS"))
    o.stereo.candidate_grad_radius = std::atoi(e);
  lsd::LsdSlam slam(o, k, 1);
  std::map<int, lsd::KeyframeSnapshot> first, last;
  std::map<int, int> revisions;
  std::vector<lsd::Vec3> est, gtp;
  std::vector<int> est_seq;
  double dep_ms = 0, trk_ms = 0;
  int n_dep = 0, lost = 0;
  const int n = std::min(frames, s.size());
  for (int i = 0; i < n; ++i) {
    const lsd::TrackResult r = slam.Process(Grey(s, i), s.t_ns(i), i);
    if (r.state == trailscope::TrackingState::kLost) ++lost;
    trk_ms += r.timings.tracking_ms;
    if (r.timings.depth_update_ms > 0) dep_ms += r.timings.depth_update_ms, ++n_dep;
    if (r.pose_valid) {
      est.push_back(r.T_world_cam.translation());
      gtp.push_back(s.pose(i).translation());
    }
    for (int id : r.changed_keyframes) {
      lsd::KeyframeSnapshot sn = slam.Snapshot(id);
      if (!first.count(id)) first[id] = sn;
      ++revisions[id];
      last[id] = std::move(sn);
    }
  }
  const trailscope::eval::AteResult al = trailscope::eval::AteOfPositions(est, gtp);
  std::printf(
      "frames %d lost %d keyframes %zu ATE %.3f%% (scale gt/est %.4f); mean tracking %.2f ms, "
      "depth %.2f ms\n",
      n, lost, last.size(), 100 * al.rmse_fraction_of_path, al.alignment.scale, trk_ms / n,
      dep_ms / std::max(1, n_dep));
  std::vector<double> e_first, e_last, e_glob, cov;
  for (const auto& [id, sn] : last) {
    const cv::Mat gt = GtIdepth(s.load_depth_m(sn.seq));
    const Err a = Score(first[id].idepth, gt, -1), b = Score(sn.idepth, gt, -1);
    // Global: world idepth = idepth / s_kf; metres = world / s_align → gt idepth·(s_kf·s_align).
    const Err c = Score(sn.idepth, gt, sn.T_world_cam.scale() * al.alignment.scale);
    std::printf(
        "kf %3d seq %3d revs %3d cov %.3f | first rel %.3f (>30%% %.2f) | last rel %.3f p90 %.3f "
        ">30%% %.2f | "
        "global-scale rel %.3f (bias %+.3f)\n",
        id, sn.seq, revisions[id], sn.coverage, a.med_rel, a.frac_bad, b.med_rel, b.p90_rel,
        b.frac_bad, c.med_rel, c.med_log);
    if (id > 0)
      e_first.push_back(a.med_rel), e_last.push_back(b.med_rel), e_glob.push_back(c.med_rel);
    cov.push_back(sn.coverage);
  }
  std::printf("median over keyframes (id>0): first %.3f last %.3f global %.3f coverage %.3f\n",
              Med(e_first), Med(e_last), Med(e_glob), Med(cov));
  for (int id : detail) {
    if (!last.count(id)) continue;
    const lsd::KeyframeSnapshot& sn = last[id];
    const cv::Mat gt = GtIdepth(s.load_depth_m(sn.seq));
    const Err b = Score(sn.idepth, gt, -1);
    const lsd::ImagePyramid kp = lsd::BuildPyramid(sn.grey, k);
    const cv::Mat gm = kp.igg[0];
    std::printf("keyframe %d (seq %d), per-keyframe scale %.4f:\n", id, sn.seq, b.scale);
    Breakdown("|grad|", sn.idepth, gt, b.scale, {5, 10, 15, 20, 30, 50},
              [&](int x, int y) { return std::sqrt(gm.at<cv::Vec4f>(y, x)[3]); });
    Breakdown("gt depth m", sn.idepth, gt, b.scale, {3, 5, 8, 12, 20, 35},
              [&](int x, int y) { return 1.0 / gt.at<float>(y, x); });
    Breakdown("row", sn.idepth, gt, b.scale, {60, 120, 180, 240, 300, 360, 420},
              [&](int, int y) { return y * 480.0 / k.height; });
    Breakdown("sqrt var", sn.idepth, gt, b.scale, {0.01, 0.02, 0.05, 0.1, 0.2, 0.3},
              [&](int x, int y) { return std::sqrt(sn.variance.at<float>(y, x)); });
    ErrorPng("/tmp/lsd_kf" + std::to_string(id) + ".png", sn.grey, sn.idepth, gt, b.scale);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.size() >= 4 && a[0] == "gtpose")
    return GtPose(a[1], std::stoi(a[2]), std::stoi(a[3]), a.size() > 4 ? a[4] : "none",
                  a.size() > 5 ? a[5] : "");
  if (a.size() >= 2 && a[0] == "twoview")
    return TwoView(a[1], a.size() > 2 ? std::stoi(a[2]) : 0, a.size() > 3);
  if (a.size() >= 3 && a[0] == "slam") {
    std::vector<int> detail;
    for (size_t i = 4; i < a.size(); ++i) detail.push_back(std::stoi(a[i]));
    return Slam(a[1], std::stoi(a[2]), a.size() > 3 ? a[3] : "random", detail);
  }
  std::fprintf(stderr, "usage: see the header of depth_lsd_diag.cpp\n");
  return 2;
}
