// Measures how hard a trailsim scenario is, in memory (nothing written but an optional strip):
// per world seed, the hit rates of the two baselines by eval's trail-success rule (tools/eval:
// TrailSuccessEvaluator, the code `trailscope eval` scores with) — the fixed bottom-centre region
// and detector_brightband's core (the brightest band of the lower half) — the frames without a
// visible trail (negatives), and the luma rule of issue 14's `litter` (the mean luma of the trail
// pixels of the lower half no higher than that of the other ground pixels there).
// A developer tool (built, not a test):
//   trailscope_scenario_stats SCENARIO [--seeds 1,2,3,4,5] [--frames 300] [--size 640x480]
//                             [--from 50] [--band-width F] [--strip FILE.png] [--strip-every N]
//                             [--verbose]
// --strip: tiles of every N-th scored frame (default 50) of the first seed: trail outlined yellow,
// the fixed region white, the brightest band magenta.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "benchmark_measures.h"
#include "trailscope/detector_brightband/bright_band.h"
#include "trailscope/eval/baseline_region.h"
#include "trailscope/eval/statistics.h"
#include "trailscope/eval/trail_success_evaluator.h"
#include "trailscope/trailsim/image_effects.h"
#include "trailscope/trailsim/renderer.h"
#include "trailscope/trailsim/scenario_params.h"

namespace sim = trailscope::trailsim;
namespace ev = trailscope::eval;

namespace {

struct Args {
  std::string scenario;
  std::vector<int> seeds = {1, 2, 3, 4, 5};
  int frames = 300, width = 640, height = 480, from = 50;
  std::string strip;
  int strip_every = 50;
  bool verbose = false;
  trailscope::detector_brightband::BrightBandOptions band;
};

[[noreturn]] void Usage(const std::string& msg) {
  std::cerr << "trailscope_scenario_stats: " << msg
            << "\nusage: trailscope_scenario_stats SCENARIO [--seeds 1,2,3] [--frames N] "
               "[--size WxH] [--from F] [--band-width F] [--strip FILE.png] [--strip-every N] "
               "[--verbose]\n";
  std::exit(2);
}

Args Parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) Usage("missing value after " + f);
      return argv[++i];
    };
    if (f == "--seeds") {
      a.seeds.clear();
      std::stringstream in(value());
      for (std::string s; std::getline(in, s, ',');) a.seeds.push_back(std::stoi(s));
    } else if (f == "--frames") {
      a.frames = std::stoi(value());
    } else if (f == "--size") {
      const std::string s = value();
      const size_t x = s.find('x');
      if (x == std::string::npos) Usage("--size needs WxH");
      a.width = std::stoi(s.substr(0, x)), a.height = std::stoi(s.substr(x + 1));
    } else if (f == "--from") {
      a.from = std::stoi(value());
    } else if (f == "--band-width") {
      a.band.band_width_fraction = std::stod(value());
    } else if (f == "--strip") {
      a.strip = value();
    } else if (f == "--strip-every") {
      a.strip_every = std::max(1, std::stoi(value()));
    } else if (f == "--verbose") {
      a.verbose = true;
    } else if (!f.empty() && f[0] != '-' && a.scenario.empty()) {
      a.scenario = f;
    } else {
      Usage("unknown argument " + f);
    }
  }
  if (a.scenario.empty()) Usage("no scenario");
  return a;
}

// The frame with the ground-truth trail outlined (yellow), the fixed region (white) and the
// brightest band (magenta), each drawn thin.
cv::Mat Tile(const sim::RenderedFrame& f, const cv::Mat& bgr, const cv::Mat& fixed_region,
             const cv::Rect& band, const std::string& label) {
  cv::Mat img = bgr.clone();
  const int thick = std::max(1, img.cols / 320);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(fixed_region.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::drawContours(img, contours, -1, cv::Scalar(255, 255, 255), thick);
  cv::rectangle(img, band, cv::Scalar(255, 0, 255), thick);
  contours.clear();
  cv::findContours(f.trail_mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  cv::drawContours(img, contours, -1, cv::Scalar(0, 220, 255), thick + 1);
  cv::Mat tile;
  cv::resize(img, tile, cv::Size(320, 320 * img.rows / img.cols), 0, 0, cv::INTER_AREA);
  cv::putText(tile, label, cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.36, cv::Scalar(0, 0, 0), 3,
              cv::LINE_AA);
  cv::putText(tile, label, cv::Point(4, 14), cv::FONT_HERSHEY_SIMPLEX, 0.36,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return tile;
}

}  // namespace

int main(int argc, char** argv) {
  const Args a = Parse(argc, argv);
  const sim::ScenarioParams params = sim::scenario_by_name(a.scenario);
  const trailscope::PinholeCamera cam = sim::camera_for_size(a.width, a.height);
  std::vector<double> baseline_rates, band_rates, luma_rates, negatives_all;
  std::vector<cv::Mat> tiles;
  std::printf("%s, %d frames %dx%d, scored from frame %d\n", a.scenario.c_str(), a.frames, a.width,
              a.height, a.from);
  for (int seed : a.seeds) {
    const sim::World w = sim::make_world(params, static_cast<uint64_t>(seed), a.frames);
    const sim::Renderer renderer(w, cam);
    ev::TrailSuccessEvaluator evaluator;
    int luma_frames = 0, luma_ok = 0, small_trail = 0;
    double contrast_sum = 0;
    for (int i = a.from; i < a.frames; ++i) {
      sim::RenderedFrame f = renderer.render(i);
      cv::Mat bgr = f.bgr.clone();
      sim::apply_image_effects(renderer, f, &bgr);
      cv::Mat grey;
      cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
      const cv::Rect band_rect =
          trailscope::detector_brightband::FindBrightestBand(grey, a.band).band;
      const cv::Mat band = trailscope::detector_brightband::BandMask(grey.size(), band_rect);
      const auto& e = evaluator.Process(i, false, band, f.trail_mask);
      const int trail_px = cv::countNonZero(f.trail_mask);
      if (trail_px > 0 && trail_px < 0.01 * f.trail_mask.total()) ++small_trail;
      const sim::testing::LumaComparison luma = sim::testing::CompareTrailLuma(w, cam, f, bgr);
      const double trail_luma = luma.trail, other_luma = luma.other;
      if (luma.defined) {
        ++luma_frames;
        luma_ok += luma.trail_not_brighter() ? 1 : 0;
        contrast_sum += trail_luma - other_luma;
      }
      if (a.verbose)
        std::printf(
            "  seed %d frame %d: trail px %d, baseline %s (%.2f inside), luma trail %.1f "
            "other %.1f\n",
            seed, i, trail_px,
            e.baseline.negative ? "negative"
            : e.baseline.hit    ? "hit"
                                : "miss",
            e.baseline.inside_fraction, trail_luma, other_luma);
      if (!a.strip.empty() && seed == a.seeds.front() && (i - a.from) % a.strip_every == 0) {
        char label[96];
        std::snprintf(label, sizeof(label), "%s seed %d frame %d: fixed %s, band %s",
                      a.scenario.c_str(), seed, i,
                      e.baseline.negative ? "-" : (e.baseline.hit ? "hit" : "miss"),
                      e.hypothesis.negative ? "-" : (e.hypothesis.hit ? "hit" : "miss"));
        tiles.push_back(Tile(f, bgr, ev::BaselineRegion(bgr.size()), band_rect, label));
      }
    }
    using S = ev::TrailSuccessEvaluator::Source;
    const ev::TrailSuccessSummary s =
        evaluator.Summarize(S::kBaseline, ev::TrailSuccessEvaluator::FrameSet::kAll);
    baseline_rates.push_back(s.hit_rate);
    const ev::TrailSuccessSummary bs =
        evaluator.Summarize(S::kHypothesis, ev::TrailSuccessEvaluator::FrameSet::kAll);
    band_rates.push_back(bs.hit_rate);
    negatives_all.push_back(s.negative_frames);
    const double luma_rate = luma_frames > 0 ? static_cast<double>(luma_ok) / luma_frames : NAN;
    luma_rates.push_back(luma_rate);
    std::printf(
        "seed %d: fixed region %.3f (%d/%d), brightest band %.3f, negatives %d, trail < 1%% of the "
        "image on %d frames, luma rule %.3f of %d frames (mean trail - other %.1f)\n",
        seed, s.hit_rate, s.hits, s.positive_frames, bs.hit_rate, s.negative_frames, small_trail,
        luma_rate, luma_frames, luma_frames ? contrast_sum / luma_frames : NAN);
    std::fflush(stdout);
  }
  const ev::MeanStd b = ev::ComputeMeanStd(baseline_rates), l = ev::ComputeMeanStd(luma_rates);
  const ev::MeanStd n = ev::ComputeMeanStd(negatives_all);
  std::printf(
      "mean: fixed region %.3f +- %.3f, negatives %.1f per flight, luma rule %.3f +- %.3f\n",
      b.mean, b.std, n.mean, l.mean, l.std);
  if (!a.strip.empty() && !tiles.empty()) {
    cv::Mat strip;
    cv::hconcat(tiles, strip);
    cv::imwrite(a.strip, strip);
  }
  return 0;
}
