// Diagnosis of ground_ransac's obstacle masks on a trailsim sequence (not a test; issue 5):
//   trailscope_ground_diagnose SEQ_DIR [FRAMES] [key=value ...]
// Runs depth_oracle's core and ground_ransac's core directly (no graph), keyframe every 10 frames,
// and scores ground_ransac's own 80x60 mask (and the same after the detector's 5x5 median) against
// obstacle_mask/ reduced by eval's area rule. On keyframes every ground-truth obstacle pixel is
// explained: hit at full resolution, no depth, below the obstacle threshold (with its true height
// above the terrain), or above it but not drawn (lost in the filters), binned by depth.
// Options: density=dense|semi_dense|sparse noise=SIGMA every=N median=K max_depth=M
//   var=MAX_REL_VAR rule=depth|height support=0|1 base_var=V margin=υ leaf=L
//   units=relative|absolute budget=N union=N verbose=0|1
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "trailscope/depth_oracle/depth_oracle.h"
#include "trailscope/eval/mask_metrics.h"
#include "trailscope/eval/mask_resize.h"
#include "trailscope/ground_ransac/ground_ransac.h"
#include "trailscope/trailsim/scenario_params.h"
#include "trailscope/trailsim/sequence_reader.h"
#include "trailscope/trailsim/world.h"

namespace g = trailscope::ground_ransac;
namespace sim = trailscope::trailsim;
namespace ev = trailscope::eval;
namespace oracle = trailscope::depth_oracle;

namespace {

constexpr int kBins = 6;
const double kBinEdges[kBins + 1] = {0, 5, 10, 20, 30, 45, 1e9};

struct Tally {
  // per depth bin
  std::array<long, kBins> gt{}, hit{}, no_depth{}, below{}, lost{}, lost_sor{};
  std::array<double, kBins> below_true_h{};  // sum of true heights above terrain of "below" pixels
  std::array<double, kBins> below_plane_h{};
  std::array<long, kBins> below_under_05{};  // below-threshold pixels with true height < 0.5 m
  // False positives (drawn, not ground truth) by the depth of the surface seen in the pixel:
  // drawn over a farther surface (a footprint overhanging an obstacle's silhouette), or over the
  // surface itself, which lies below the ground truth's 0.25 m above the terrain (terrain above
  // the fitted plane, low vegetation), or other.
  std::array<long, kBins> fp{}, fp_overhang{}, fp_low{};
};

int Bin(double z) {
  for (int b = 0; b < kBins; ++b)
    if (z < kBinEdges[b + 1]) return b;
  return kBins - 1;
}

struct Mean {
  double sum = 0;
  long n = 0;
  void add(double v) {
    if (std::isfinite(v)) sum += v, ++n;
  }
  double get() const { return n ? sum / n : NAN; }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: trailscope_ground_diagnose SEQ_DIR [FRAMES] [key=value ...]\n";
    return 2;
  }
  const sim::SequenceReader seq(argv[1]);
  int frames = seq.size();
  std::map<std::string, std::string> kv;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos)
      frames = std::min(frames, std::stoi(a));
    else
      kv[a.substr(0, eq)] = a.substr(eq + 1);
  }
  auto num = [&](const char* k, double def) { return kv.count(k) ? std::stod(kv[k]) : def; };

  oracle::OracleOptions oo;
  oo.keyframe_every_n = static_cast<int>(num("every", 10));
  if (kv.count("density"))
    oo.density = trailscope::ParseDepthDensity(kv["density"]).value_or(oo.density);
  oo.idepth_noise_sigma = num("noise", 0.0);

  g::GroundRansacOptions go;
  if (kv.count("margin")) go.segmenter.obstacle_margin = num("margin", 0.07);
  if (kv.count("leaf")) go.segmenter.voxel_leaf = num("leaf", 0.02);
  if (kv.count("budget")) go.segmenter.max_points_after_voxel = static_cast<int>(num("budget", 0));
  if (kv.count("union")) go.accumulator.keyframes_in_union = static_cast<int>(num("union", 10));
  if (kv.count("var")) go.backprojection.max_relative_depth_variance = num("var", 1e-3);
  if (kv.count("rule") && kv["rule"] == "depth")
    go.backprojection.confidence_rule = g::BackProjectionOptions::ConfidenceRule::kDepth;
  if (kv.count("support"))
    go.backprojection.neighbour_support_for_semi_dense = num("support", 1) != 0;
  if (kv.count("base_var")) oo.base_variance = num("base_var", 1e-6);
  if (kv.count("max_depth")) go.segmenter.max_depth = num("max_depth", 0);
  if (kv.count("units") && kv["units"] == "absolute")
    go.segmenter.units = g::DistanceUnits::kAbsolute;
  const int median = static_cast<int>(num("median", 5));
  const bool verbose = num("verbose", 0) != 0;
  g::GroundRansac core(go, 7);
  oracle::DepthOracle orc(oo, 7);

  // The world, for the true height above the terrain (the sequence records scenario and seed).
  const sim::World world =
      sim::make_world(sim::scenario_by_name(seq.scenario_name()), seq.seed(), seq.size());

  const trailscope::PinholeCamera& sc = seq.camera();
  const trailscope::PinholeCamera cam{sc.fx, sc.fy, sc.cx, sc.cy, sc.width, sc.height};
  const cv::Size det(80, 60);
  Mean kf_iou, kf_p, kf_r, kf_iou_med, kf_p_med, kf_r_med, bt_iou, bt_iou_med, full_iou;
  Mean unit, leaf, thr, gamma, ms;
  Tally t;
  long cells_gt = 0, cells_hit_raw = 0, cells_hit_med = 0, cells_fp_raw = 0, cells_fp_med = 0;
  int valid_kf = 0, kfs = 0;
  for (int i = 0; i < frames; ++i) {
    oracle::OracleInput in;
    in.seq = i, in.t_ns = seq.t_ns(i), in.bgr = seq.load_bgr(i), in.depth_m = seq.load_depth_m(i);
    in.T_world_cam = seq.pose(i);
    const oracle::OracleResult r = orc.process(in);
    if (!r.ok) continue;
    const cv::Mat gt_full = seq.load_obstacle_mask(i);
    const cv::Mat gt80 = ev::ResizeMask(gt_full, det);
    g::Similarity3 T;
    T.rotation = r.T_world_cam.rotation(), T.translation = r.T_world_cam.translation(),
    T.scale = 1.0;
    cv::Mat pred80, pred_full;
    g::GroundResult res;
    if (r.is_keyframe) {
      ++kfs;
      g::KeyframeView v;
      v.id = r.keyframe.id, v.revision = 0;
      v.density = r.keyframe.density;
      v.inverse_depth = r.keyframe.idepth, v.variance = r.keyframe.variance;
      v.camera = cam;
      T.rotation = r.keyframe.T_world_cam.rotation(),
      T.translation = r.keyframe.T_world_cam.translation();
      v.T_world_cam = T;
      res = core.ProcessKeyframe(v);
      if (!res.valid) {
        if (verbose) std::cout << "kf " << v.id << " frame " << i << ": " << res.reason << "\n";
        continue;
      }
      ++valid_kf;
      pred80 = res.mask.detector.clone();
      pred_full = res.mask.binary;
      unit.add(res.segmentation.unit), leaf.add(res.segmentation.effective_leaf);
      thr.add(res.segmentation.obstacle_threshold),
          gamma.add(res.segmentation.mean_inlier_distance);
      ms.add(res.timings.total_ms);
    } else {
      const g::FrameMaskResult f = core.ReprojectForFrame(T, cam);
      if (!f.valid) continue;
      pred80 = f.mask.detector.clone();
    }
    cv::Mat med80 = pred80 * 255;
    if (median >= 3) cv::medianBlur(med80, med80, median);
    const ev::MaskScores s = ev::CompareMasks(pred80 * 255, gt80);
    const ev::MaskScores sm = ev::CompareMasks(med80, gt80);
    if (r.is_keyframe) {
      if (std::isfinite(s.iou)) kf_iou.add(s.iou), kf_p.add(s.precision), kf_r.add(s.recall);
      if (std::isfinite(sm.iou))
        kf_iou_med.add(sm.iou), kf_p_med.add(sm.precision), kf_r_med.add(sm.recall);
      const ev::MaskScores sf = ev::CompareMasks(pred_full, gt_full);
      full_iou.add(sf.iou);
      cells_gt += cv::countNonZero(gt80);
      cells_hit_raw += cv::countNonZero(gt80 & (pred80 != 0));
      cells_hit_med += cv::countNonZero(gt80 & (med80 != 0));
      cells_fp_raw += cv::countNonZero(~gt80 & (pred80 != 0));
      cells_fp_med += cv::countNonZero(~gt80 & (med80 != 0));
      if (verbose)
        std::cout << "kf " << res.keyframe_id << " frame " << i << ": IoU " << s.iou << " (P "
                  << s.precision << " R " << s.recall << ") median " << sm.iou << "; unit "
                  << res.segmentation.unit << " leaf " << res.segmentation.effective_leaf << " thr "
                  << res.segmentation.obstacle_threshold << " pts " << res.accumulated_points << "/"
                  << res.segmentation.after_voxel << "/" << res.segmentation.after_outliers
                  << " obst " << res.segmentation.obstacle_points_count << " "
                  << res.timings.total_ms << " ms\n";

      // Pixel explanation. SOR-filtered points drawn like obstacles, to tell "lost in SOR".
      std::vector<Eigen::Vector3f> filtered;
      for (const auto& lp : res.segmentation.labelled)
        if (lp.label == trailscope::PointLabel::kFiltered) filtered.push_back(lp.position);
      const g::ObstacleMask fm =
          g::RenderObstacleMask(filtered, res.segmentation.effective_leaf, cam, go.mask);
      const cv::Mat depth = seq.load_depth_m(i);
      const Eigen::Isometry3d Twc = seq.pose(i);
      const double th = res.segmentation.obstacle_threshold;
      for (int y = 0; y < gt_full.rows; ++y)
        for (int x = 0; x < gt_full.cols; ++x) {
          if (!gt_full.at<uint8_t>(y, x)) continue;
          const float z = depth.at<float>(y, x);
          const int b = Bin(z > 0 ? z : 1e8);
          ++t.gt[b];
          if (pred_full.at<uint8_t>(y, x)) {
            ++t.hit[b];
            continue;
          }
          if (!(z > oo.min_depth_m && z <= oo.max_depth_m)) {
            ++t.no_depth[b];
            continue;
          }
          const Eigen::Vector3d X((x - cam.cx) / cam.fx * z, (y - cam.cy) / cam.fy * z, z);
          const double h = res.plane.SignedHeight(X);
          if (h <= th) {
            ++t.below[b];
            const Eigen::Vector3d W = Twc * X;
            const double true_h =
                W.z() - world.height(static_cast<float>(W.x()), static_cast<float>(W.y()));
            t.below_true_h[b] += true_h;
            t.below_plane_h[b] += h;
            if (true_h < 0.5) ++t.below_under_05[b];
          } else {
            ++t.lost[b];
            if (fm.binary.at<uint8_t>(y, x)) ++t.lost_sor[b];
          }
        }
      for (int y = 0; y < gt_full.rows; ++y)
        for (int x = 0; x < gt_full.cols; ++x) {
          if (gt_full.at<uint8_t>(y, x) || !pred_full.at<uint8_t>(y, x)) continue;
          const float z = depth.at<float>(y, x);
          const int b = Bin(z > 0 ? z : 1e8);
          ++t.fp[b];
          const float drawn = res.mask.depth.empty() ? 0.0f : res.mask.depth.at<float>(y, x);
          if (drawn > 0 && z > drawn + 2.0 * res.segmentation.effective_leaf) {
            ++t.fp_overhang[b];
            continue;
          }
          if (z > oo.min_depth_m && z <= oo.max_depth_m) {
            const Eigen::Vector3d X((x - cam.cx) / cam.fx * z, (y - cam.cy) / cam.fy * z, z);
            const Eigen::Vector3d W = Twc * X;
            const double true_h =
                W.z() - world.height(static_cast<float>(W.x()), static_cast<float>(W.y()));
            if (true_h < 0.25) ++t.fp_low[b];
          }
        }
    } else {
      if (std::isfinite(s.iou)) bt_iou.add(s.iou);
      if (std::isfinite(sm.iou)) bt_iou_med.add(sm.iou);
    }
  }
  std::printf(
      "keyframes %d valid %d; unit %.2f leaf %.3f gamma %.3f threshold %.3f (m); %.1f ms/kf\n", kfs,
      valid_kf, unit.get(), leaf.get(), gamma.get(), thr.get(), ms.get());
  std::printf(
      "ground_ransac mask @80x60: keyframes IoU %.3f (P %.3f R %.3f), in-between %.3f; full-res kf "
      "IoU %.3f\n",
      kf_iou.get(), kf_p.get(), kf_r.get(), bt_iou.get(), full_iou.get());
  std::printf("after %dx%d median:        keyframes IoU %.3f (P %.3f R %.3f), in-between %.3f\n",
              median, median, kf_iou_med.get(), kf_p_med.get(), kf_r_med.get(), bt_iou_med.get());
  std::printf("kf cells: gt %ld, hit raw %ld / median %ld, false pos raw %ld / median %ld\n",
              cells_gt, cells_hit_raw, cells_hit_med, cells_fp_raw, cells_fp_med);
  std::printf("GT obstacle pixels on keyframes by depth (full res):\n");
  std::printf("%10s %9s %7s %7s %7s %7s %7s | below: true h, plane h, <0.5m\n", "depth m", "gt",
              "hit", "nodepth", "below", "lost", "(sor)");
  for (int b = 0; b < kBins; ++b) {
    const double n = std::max<long>(1, t.gt[b]);
    const double nb = std::max<long>(1, t.below[b]);
    std::printf("%4.0f-%-5.0f %9ld %6.1f%% %6.1f%% %6.1f%% %6.1f%% %6.1f%% | %.2f %.2f %.0f%%\n",
                kBinEdges[b], std::min(kBinEdges[b + 1], 99.0), t.gt[b], 100 * t.hit[b] / n,
                100 * t.no_depth[b] / n, 100 * t.below[b] / n, 100 * t.lost[b] / n,
                100 * t.lost_sor[b] / n, t.below_true_h[b] / nb, t.below_plane_h[b] / nb,
                100.0 * t.below_under_05[b] / nb);
  }
  std::printf("false-positive pixels on keyframes by depth of the surface seen (full res):\n");
  std::printf("%10s %9s %9s %9s\n", "depth m", "fp", "overhang", "low surf");
  for (int b = 0; b < kBins; ++b) {
    const double n = std::max<long>(1, t.fp[b]);
    std::printf("%4.0f-%-5.0f %9ld %8.1f%% %8.1f%%\n", kBinEdges[b],
                std::min(kBinEdges[b + 1], 99.0), t.fp[b], 100 * t.fp_overhang[b] / n,
                100 * t.fp_low[b] / n);
  }
  return 0;
}
