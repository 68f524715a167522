// Developer diagnostics of the trail_wedge detector core on rendered or photo sequences (issue 14;
// built, not registered as a test): per sequence the hit rate of the wedge region and of the fixed
// region over frames [from, end), every `every`-th frame (the tracker still sees every frame).
//
//   trailscope_wedge_diag [--from 50] [--every 2] [--seed 1] [--obstacles none|gt|RUN_DIR]
//                         [--horizon-gt | --horizon RUN_DIR] [--photo]
//                         [--set key=value ...] [-v] SEQ_DIR...
// --obstacles gt: the ground-truth obstacle mask area-reduced to 80x60 (a stand-in for exact
// depth); RUN_DIR: RUN_DIR/masks/<frame>_obstacles.png of a `trailscope run --save-masks` output.
// --horizon RUN_DIR: the horizon of each frame's valid ground plane in RUN_DIR/frames.jsonl (what
// the node got in that run); --horizon-gt: the ground-truth plane's.
// --hypotheses RUN_DIR: the validator's appearance check on that run's trail masks.
// --photo: hovering photo sequences, scored by the last-10 rule (hit when >= 5 of the last 10 hit).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "trailscope/eval/baseline_region.h"
#include "trailscope/eval/trail_success.h"
#include "trailscope/records/frames_jsonl.h"
#include "trailscope/trail_wedge/wedge_tracker.h"
#include "trailscope/trailsim/sequence_reader.h"

using namespace trailscope;
using trail_wedge::WedgeDetectorOptions;

namespace {

std::map<std::string, std::function<void(WedgeDetectorOptions&, double)>> Setters() {
  std::map<std::string, std::function<void(WedgeDetectorOptions&, double)>> m;
#define REAL(name, field) m[name] = [](WedgeDetectorOptions& o, double x) { o.field = x; };
#define INT(name, field) m[name] = [](WedgeDetectorOptions& o, double x) { o.field = int(x); };
#define FLAG(name, field) m[name] = [](WedgeDetectorOptions& o, double x) { o.field = x != 0; };
  INT("work_width", features.work_width);
  INT("work_height", features.work_height);
  REAL("smoothing_sigma", features.smoothing_sigma);
  INT("texture_scale", features.texture_scale);
  INT("texture_window", features.texture_window);
  INT("obstacle_median", features.obstacle_median);
  FLAG("exclude_obstacles", features.exclude_obstacles);
  REAL("flank_width", score.flank_width);
  REAL("top_skip", score.top_skip);
  INT("row_step", score.row_step);
  INT("bands", score.bands);
  m["fisher"] = [](WedgeDetectorOptions& o, double x) {
    o.score.measure = x != 0 ? trail_wedge::ContrastMeasure::kFisher
                             : trail_wedge::ContrastMeasure::kBhattacharyya;
  };
  REAL("lightness_weight", score.lightness_weight);
  REAL("colour_weight", score.colour_weight);
  REAL("texture_weight", score.texture_weight);
  REAL("saturation_weight", score.saturation_weight);
  REAL("smoothness_weight", score.smoothness_weight);
  REAL("min_flank_fraction", score.min_flank_fraction);
  REAL("one_sided_weight", score.one_sided_weight);
  REAL("verge_similarity_weight", score.verge_similarity_weight);
  REAL("one_sided_verge_similarity", score.one_sided_verge_similarity);
  REAL("rarity_exponent", score.rarity_exponent);
  INT("appearance_bins", features.appearance_bins);
  INT("rarity_row_step", score.rarity_row_step);
  REAL("min_area", score.min_area);
  REAL("obstacle_exponent", score.obstacle_exponent);
  FLAG("relative_obstacles", score.relative_obstacles);
  REAL("memory_weight", score.memory_weight);
  INT("initial_samples", tracker.initial_samples);
  INT("initial_refined", tracker.initial_refined);
  INT("local_samples", tracker.local_samples);
  INT("global_samples", tracker.global_samples);
  REAL("switch_margin", tracker.switch_margin);
  REAL("local_spread_u", tracker.local_spread_u);
  REAL("local_spread_v", tracker.local_spread_v);
  INT("refine_levels", tracker.refine_levels);
  REAL("memory_rate", tracker.memory_rate);
  REAL("max_apex", tracker.max_apex);
  REAL("centre_outside", tracker.centre_outside);
  REAL("min_score", tracker.min_score);
  REAL("apex_below_horizon", tracker.apex_below_horizon);
  REAL("region_width", region.width);
  REAL("region_top", region.top);
#undef REAL
#undef INT
#undef FLAG
  return m;
}

std::string Base(const std::string& dir) {
  std::string d = dir;
  while (!d.empty() && d.back() == '/') d.pop_back();
  return d.substr(d.find_last_of('/') + 1);
}

// The wedge that best fits the ground-truth trail mask (least-squares lines through its left and
// right edges on the lower 70% of its rows), for comparing scores; never shown to the tracker.
bool FitGtWedge(const cv::Mat& gt_full, cv::Size work, trail_wedge::Wedge* w) {
  cv::Mat gt;
  cv::resize(gt_full, gt, work, 0, 0, cv::INTER_AREA);
  std::vector<cv::Point2d> left, right;
  int top = -1;
  for (int v = 0; v < gt.rows; ++v) {
    const uint8_t* row = gt.ptr<uint8_t>(v);
    int l = -1, r = -1;
    for (int u = 0; u < gt.cols; ++u)
      if (row[u] > 127) r = u, l = l < 0 ? u : l;
    if (l < 0) continue;
    if (top < 0) top = v;
    left.push_back({double(v), double(l)}), right.push_back({double(v), double(r)});
  }
  if (left.size() < 6) return false;
  const size_t start = left.size() * 3 / 10;
  auto fit = [&](const std::vector<cv::Point2d>& p, double* a, double* b) {
    double n = 0, sv = 0, su = 0, svv = 0, svu = 0;
    for (size_t i = start; i < p.size(); ++i)
      n += 1, sv += p[i].x, su += p[i].y, svv += p[i].x * p[i].x, svu += p[i].x * p[i].y;
    const double den = n * svv - sv * sv;
    *a = den != 0 ? (n * svu - sv * su) / den : 0, *b = (su - *a * sv) / n;  // u = a v + b
  };
  double al, bl, ar, br;
  fit(left, &al, &bl), fit(right, &ar, &br);
  const double h = gt.rows;
  w->bottom_left = al * h + bl, w->bottom_right = ar * h + br;
  const double dv = al - ar;
  w->apex_v = std::abs(dv) > 1e-6 ? (br - bl) / dv : top;
  w->apex_v = std::max(w->apex_v, double(top));
  w->apex_u = al * w->apex_v + bl;
  return true;
}

// Per frame (by seq) of a run's frames.jsonl, the horizon row of its valid ground plane, or
// kNoHorizon. eval's reader checks the file and throws naming the line.
std::vector<double> RunHorizons(const std::string& path) {
  std::vector<records::FrameRecord> records;
  try {
    records = records::ReadFramesJsonl(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "--horizon: %s\n", e.what());
    std::exit(2);
  }
  std::vector<double> rows;
  for (const records::FrameRecord& r : records) {
    if (r.seq < 0) continue;
    if (static_cast<size_t>(r.seq) >= rows.size())
      rows.resize(r.seq + 1, trail_wedge::WedgeTracker::kNoHorizon);
    if (r.ground && r.ground->valid) rows[r.seq] = r.ground->horizon_row;
  }
  return rows;
}

// --draw DIR: DIR/<seq>_<frame>.png, the frame with the ground-truth trail's outline (blue), the
// whole wedge (yellow; red when not valid), the horizon (green) and the score.
void DrawFrame(const std::string& dir, const std::string& name, int frame, const cv::Mat& bgr,
               const cv::Mat& gt, const trail_wedge::WedgeResult& r,
               const trail_wedge::FeatureImage& f, double horizon) {
  cv::Mat im = bgr.clone();
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(gt > 0, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(im, contours, -1, {255, 0, 0}, 2);
  const cv::Mat whole = trail_wedge::RasteriseRegion(
      r.wedge, {f.width(), f.height()}, trail_wedge::RegionOptions{1.0, 0.0}, bgr.size());
  contours.clear();
  cv::findContours(whole, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(im, contours, -1, r.valid ? cv::Scalar{0, 255, 255} : cv::Scalar{0, 0, 255}, 2);
  if (std::isfinite(horizon))
    cv::line(im, {0, static_cast<int>(horizon)}, {im.cols, static_cast<int>(horizon)}, {0, 255, 0});
  char text[128];
  std::snprintf(text, sizeof text, "%d s=%.2f L=%.2f R=%.2f v=%.2f r=%.2f", frame, r.score.total,
                r.score.left, r.score.right, r.score.verge_similarity, r.score.rarity);
  cv::putText(im, text, {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {255, 255, 255}, 2);
  char path[512];
  std::snprintf(path, sizeof path, "%s/%s_%06d.png", dir.c_str(), name.c_str(), frame);
  cv::imwrite(path, im);
}

}  // namespace

int main(int argc, char** argv) {
  WedgeDetectorOptions options;
  int from = 50, every = 2;
  unsigned seed = 1;
  bool gt_horizon = false;
  bool verbose = false, photo = false;
  std::string obstacles = "none", hypotheses, horizon_run, draw;
  std::vector<std::string> seqs;
  const auto setters = Setters();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--from" && i + 1 < argc)
      from = std::atoi(argv[++i]);
    else if (a == "--every" && i + 1 < argc)
      every = std::atoi(argv[++i]);
    else if (a == "--obstacles" && i + 1 < argc)
      obstacles = argv[++i];
    else if (a == "--seed" && i + 1 < argc)
      seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (a == "--horizon-gt")
      gt_horizon = true;
    else if (a == "--horizon" && i + 1 < argc)
      horizon_run = argv[++i];
    else if (a == "--photo")
      photo = true;
    else if (a == "--hypotheses" && i + 1 < argc)
      hypotheses = argv[++i];
    else if (a == "--draw" && i + 1 < argc)
      draw = argv[++i];
    else if (a == "-v")
      verbose = true;
    else if (a == "--set" && i + 1 < argc) {
      const std::string kv = argv[++i];
      const auto eq = kv.find('=');
      const auto it = setters.find(kv.substr(0, eq));
      if (eq == std::string::npos || it == setters.end()) {
        std::fprintf(stderr, "unknown --set %s\n", kv.c_str());
        return 2;
      }
      it->second(options, std::atof(kv.c_str() + eq + 1));
    } else
      seqs.push_back(a);
  }
  double sum_rate = 0, sum_fixed = 0;
  int photo_hits = 0, photo_fixed = 0, counted = 0;
  double ms_sum = 0;
  long frames_total = 0;
  for (const auto& dir : seqs) {
    trailsim::SequenceReader seq(dir);
    trail_wedge::WedgeTracker tracker(options, seed);
    trail_wedge::FeatureImage features;
    const int first = photo ? seq.size() - 10 : from;
    int hits = 0, fixed_hits = 0, scored = 0;
    // --hypotheses RUN_DIR: the validator's appearance check on that run's trail masks, per
    // (margin, min_agreement): flagged frames against the run's wrong frames.
    const double margins[] = {0.0, 0.1, -0.1};
    const double agreements[] = {0.5, 0.6, 0.7, 0.8};
    int tp[3][4] = {}, fp[3][4] = {}, wrong = 0;
    cv::Mat fixed;
    const std::vector<double> run_horizon =
        horizon_run.empty() ? std::vector<double>{} : RunHorizons(horizon_run + "/frames.jsonl");
    for (int i = 0; i < seq.size(); ++i) {
      const cv::Mat bgr = seq.load_bgr(i);
      cv::Mat mask;
      if (obstacles == "gt") {
        cv::resize(seq.load_obstacle_mask(i), mask, cv::Size(80, 60), 0, 0, cv::INTER_AREA);
        mask = mask > 0;
      } else if (obstacles != "none") {
        char name[64];
        std::snprintf(name, sizeof name, "/masks/%06d_obstacles.png", i);
        mask = cv::imread(obstacles + name, cv::IMREAD_GRAYSCALE);
        if (!mask.empty()) {  // what the node gets: ground_ransac's 80x60 area-reduced mask
          cv::resize(mask, mask, cv::Size(80, 60), 0, 0, cv::INTER_AREA);
          mask = mask > 0;
        }
      }
      const int64 t0 = cv::getTickCount();
      features.Compute(bgr, mask, options.features);
      // --horizon-gt: the ground-truth plane's horizon at the centre column (a stand-in for
      // ground_ransac's, as --obstacles gt is for its mask).
      double horizon = trail_wedge::WedgeTracker::kNoHorizon;
      if (gt_horizon && seq.has_ground()) {
        const auto& g = seq.ground(i);
        if (std::abs(g.n.y()) > 1e-12)
          horizon = seq.camera().cy - seq.camera().fy * g.n.z() / g.n.y();
      }
      if (i < static_cast<int>(run_horizon.size())) horizon = run_horizon[i];
      const auto r = tracker.Track(features, horizon);
      ms_sum += 1000.0 * (cv::getTickCount() - t0) / cv::getTickFrequency();
      ++frames_total;
      if (i < first || (i - first) % (photo ? 1 : every) != 0) continue;
      const cv::Mat gt = seq.load_trail_mask(i);
      if (fixed.empty()) fixed = eval::BaselineRegion(bgr.size());
      cv::Mat h = r.valid
                      ? trail_wedge::RasteriseRegion(r.wedge, {features.width(), features.height()},
                                                     options.region, bgr.size())
                      : cv::Mat::zeros(bgr.size(), CV_8U);
      const auto s = eval::ScoreTrailFrame(h, gt), sf = eval::ScoreTrailFrame(fixed, gt);
      if (s.negative) continue;
      if (!hypotheses.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "/masks/%06d_trail.png", i);
        const cv::Mat hyp = cv::imread(hypotheses + name, cv::IMREAD_GRAYSCALE);
        if (!hyp.empty() && cv::countNonZero(hyp) > 0 && r.valid) {
          const bool is_wrong = !eval::ScoreTrailFrame(hyp, gt).hit;
          wrong += is_wrong;
          for (int mi = 0; mi < 3; ++mi) {
            trail_wedge::Wedge wide = r.wedge;
            const double m = margins[mi] * r.wedge.BottomWidth();
            wide.bottom_left -= m, wide.bottom_right += m;
            const cv::Mat inside =
                trail_wedge::RasteriseRegion(wide, {features.width(), features.height()},
                                             trail_wedge::RegionOptions{1.0, 0.0}, hyp.size());
            const double agreement =
                cv::countNonZero(inside & (hyp != 0)) / double(cv::countNonZero(hyp));
            for (int ai = 0; ai < 4; ++ai)
              if (agreement < agreements[ai]) (is_wrong ? tp : fp)[mi][ai]++;
          }
        }
      }
      ++scored, hits += s.hit, fixed_hits += sf.hit;
      if (!draw.empty()) DrawFrame(draw, Base(dir), i, bgr, gt, r, features, horizon);
      trail_wedge::Wedge gw;
      if (verbose && FitGtWedge(gt, {features.width(), features.height()}, &gw)) {
        const auto gs = trail_wedge::ScoreWedge(features, gw, options.score, &tracker.memory());
        std::printf(
            "  gt wedge score=%.2f L=%.2f R=%.2f seen=%d%d obst=%.2f mem=%.2f rar=%.2f "
            "apex=(%.0f,%.0f) bottom=[%.0f,%.0f]\n",
            gs.total, gs.left, gs.right, gs.left_seen, gs.right_seen, gs.obstacle_excess,
            gs.memory_similarity, gs.rarity, gw.apex_u, gw.apex_v, gw.bottom_left, gw.bottom_right);
      }
      if (verbose)
        std::printf(
            "  %d %s in=%.2f score=%.2f L=%.2f R=%.2f seen=%d%d obst=%.2f mem=%.2f rar=%.2f "
            "apex=(%.0f,%.0f) bottom=[%.0f,%.0f] evals=%d%s\n",
            i, s.hit ? "hit " : "MISS", s.inside_fraction, r.score.total, r.score.left,
            r.score.right, r.score.left_seen, r.score.right_seen, r.score.obstacle_excess,
            r.score.memory_similarity, r.score.rarity, r.wedge.apex_u, r.wedge.apex_v,
            r.wedge.bottom_left, r.wedge.bottom_right, r.evaluations,
            r.searched_globally ? " global" : "");
    }
    if (!hypotheses.empty())
      for (int mi = 0; mi < 3; ++mi)
        for (int ai = 0; ai < 4; ++ai)
          std::printf(
              "  check margin %.2f agreement %.1f: wrong %d flagged %d recall %.3f "
              "precision %.3f\n",
              margins[mi], agreements[ai], wrong, tp[mi][ai] + fp[mi][ai],
              tp[mi][ai] / std::max(1.0, double(wrong)),
              tp[mi][ai] / std::max(1.0, double(tp[mi][ai] + fp[mi][ai])));
    if (scored == 0) {
      std::printf("%-28s negative (no trail)\n", Base(dir).c_str());
      continue;
    }
    const double rate = double(hits) / scored, frate = double(fixed_hits) / scored;
    std::printf("%-28s wedge %.3f  fixed %.3f  (%d frames)\n", Base(dir).c_str(), rate, frate,
                scored);
    std::fflush(stdout);
    sum_rate += rate, sum_fixed += frate, ++counted;
    photo_hits += rate >= 0.5, photo_fixed += frate >= 0.5;
  }
  if (counted > 0)
    std::printf("MEAN wedge %.3f fixed %.3f  photos-hit %d/%d (fixed %d)  %.2f ms/frame\n",
                sum_rate / counted, sum_fixed / counted, photo_hits, counted, photo_fixed,
                ms_sum / std::max(1L, frames_total));
  return 0;
}
