// Developer diagnostics for detector_swarm (issue 4): runs the algorithm core in-process on cached
// trailsim / photo sequences (no graph), scores every frame with conventions.md's rule and can dump
// the per-frame maps. Not a test; built with the integration measurements.
//   trailscope_swarm_diag SCENARIO SEED FRAMES W H [--dump DIR] [--from F] [--to T] [--every K]
//                         [--set KEY=VALUE ...]
//   trailscope_swarm_diag photo PHOTO.jpg MASK.png [--dump DIR] ...
// Prints "hit rate after learning" and a per-frame line (hit, inside fraction, centroid, peak).
#include <trailscope/detector_swarm/swarm_detector.h>
#include <trailscope/eval/baseline_region.h>
#include <trailscope/eval/trail_success.h>
#include <trailscope/host/runner.h>
#include <trailscope/trailsim/sequence_reader.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "integration_util.h"

namespace ti = trailscope::integration;
namespace ev = trailscope::eval;
namespace ds = trailscope::detector_swarm;
namespace fs = std::filesystem;

namespace {

void Apply(ds::SwarmOptions* o, const std::string& kv) {
  const auto eq = kv.find('=');
  const std::string k = kv.substr(0, eq);
  const double v = std::stod(kv.substr(eq + 1));
  if (k == "learning_frames")
    o->appearance.learning_frames = static_cast<int>(v);
  else if (k == "histogram_blend")
    o->appearance.histogram_blend = v;
  else if (k == "score_smoothing")
    o->appearance.score_smoothing = v;
  else if (k == "normaliser")
    o->conspicuity.normaliser = static_cast<ds::Normaliser>(static_cast<int>(v));
  else if (k == "normaliser_exponent")
    o->conspicuity.normaliser_exponent = v;
  else if (k == "field_feedback")
    o->agents.field_feedback = v;
  else if (k == "vote_share")
    o->agents.vote_share = v;
  else if (k == "h_max")
    o->agents.h_max = v;
  else if (k == "h_max_learning")
    o->agents.h_max_learning = v;
  else if (k == "tau")
    o->field.tau = v;
  else if (k == "clip")
    o->field.clip = v != 0;
  else if (k == "motion")
    o->motion_compensation = v != 0;
  else if (k == "walkmaps")
    o->agents.frame_pheromone = v != 0 ? ds::AgentOptions::FramePheromone::kWalkMaps
                                       : ds::AgentOptions::FramePheromone::kDeposits;
  else if (k == "learn_early")
    o->appearance.learn_in_learning_phase = v != 0;
  else if (k == "first_init")
    o->appearance.first_sample_initialises = v != 0;
  else if (k == "sample_td")
    o->appearance.sample_on_topdown = v != 0;
  else if (k == "launch_max")
    o->agents.launch_pheromone_max = v != 0;
  else if (k == "agents")
    o->agents.agents_per_map = static_cast<int>(v);
  else if (k == "yellow_half")
    o->conspicuity.yellow_half_abs_rg = v != 0;
  else
    throw std::invalid_argument("unknown key " + k);
}

void Dump(const std::string& dir, int i, const cv::Mat& bgr, const ds::TrailResult& r,
          const cv::Mat& gt) {
  char name[64];
  auto up = [&](const cv::Mat& m8) {
    cv::Mat u;
    cv::resize(m8, u, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
    cv::Mat c;
    cv::cvtColor(u, c, cv::COLOR_GRAY2BGR);
    return c;
  };
  cv::Mat f8;
  cv::normalize(r.field, f8, 0, 255, cv::NORM_MINMAX, CV_8U);
  cv::Mat img;
  cv::resize(bgr, img, cv::Size(320, 240));
  cv::Mat g;
  cv::resize(gt, g, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  std::vector<std::vector<cv::Point>> cs;
  cv::findContours(g, cs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(img, cs, -1, cv::Scalar(0, 255, 255), 1);
  cv::Mat reg = up(r.region_map);
  std::vector<std::vector<cv::Point>> rs;
  cv::Mat r8;
  cv::resize(r.region_map, r8, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  cv::findContours(r8, rs, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(img, rs, -1, cv::Scalar(0, 0, 255), 2);
  cv::Mat top, bot, all;
  cv::hconcat(std::vector<cv::Mat>{img, up(r.maps.intensity), up(r.maps.colour)}, top);
  cv::Mat ai = up(r.maps.agent_intensity), ac = up(r.maps.agent_colour);
  for (const auto& t : r.maps.traces) {
    cv::Mat& dst = t.map == 0 ? ai : ac;
    const cv::Scalar col = t.deposited ? cv::Scalar(0, 0, 255) : cv::Scalar(255, 0, 0);
    for (size_t j = 1; j < t.path.size(); ++j)
      cv::line(dst, t.path[j - 1] * 4 + cv::Point(2, 2), t.path[j] * 4 + cv::Point(2, 2), col, 1);
  }
  cv::hconcat(std::vector<cv::Mat>{up(f8), ai, ac}, bot);
  auto up32 = [&](const cv::Mat& m) {
    cv::Mat m8;
    double mx = 0;
    cv::minMaxLoc(m, nullptr, &mx);
    m.convertTo(m8, CV_8U, mx > 0 ? 255.0 / mx : 1.0);  // common zero, own max: shows the gain too
    return up(m8);
  };
  cv::Mat p8;
  r.maps.pheromone.convertTo(p8, CV_8U);
  cv::Mat row3, row4;
  cv::hconcat(std::vector<cv::Mat>{up(p8), up32(r.maps.features[0]), up32(r.maps.features[1])},
              row3);
  cv::hconcat(std::vector<cv::Mat>{up32(r.maps.features[2]), up32(r.maps.features[3]),
                                   up32(r.maps.features[4])},
              row4);
  cv::vconcat(std::vector<cv::Mat>{top, bot, row3, row4}, all);
  std::snprintf(name, sizeof name, "/%06d.png", i);
  cv::imwrite(dir + name, all);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  if (a.size() < 3) {
    std::cerr << "usage: see the header of swarm_diag.cpp\n";
    return 2;
  }
  std::string seq;
  size_t k = 0;
  int first_scored = 50;
  if (a[0] == "photo") {
    seq = ti::CachedPhotoSequence(a[1], a[2], 1, 100);
    k = 3;
    first_scored = 90;
  } else {
    seq = ti::CachedSequence(a[0], std::stoi(a[1]), std::stoi(a[2]), std::stoi(a[3]),
                             std::stoi(a[4]));
    k = 5;
  }
  ds::SwarmOptions o;
  o.keep_maps = true;
  std::string dump;
  int from = 0, to = 1 << 30, every = 1;
  bool verbose = false;
  for (; k < a.size(); ++k) {
    if (a[k] == "--dump")
      dump = a.at(++k);
    else if (a[k] == "--from")
      from = std::stoi(a.at(++k));
    else if (a[k] == "--to")
      to = std::stoi(a.at(++k));
    else if (a[k] == "--every")
      every = std::stoi(a.at(++k));
    else if (a[k] == "--set")
      Apply(&o, a.at(++k));
    else if (a[k] == "-v")
      verbose = true;
    else if (a[k] == "--first")
      first_scored = std::stoi(a.at(++k));
  }
  if (!dump.empty()) fs::create_directories(dump);
  trailscope::trailsim::SequenceReader reader(seq);
  // The seed the runner gives node "detector" under the configs' graph seed 7.
  ds::SwarmDetector det(o, trailscope::host::node_seed(7, "detector"));
  int hits = 0, n = 0, base_hits = 0;
  cv::Mat baseline;
  for (int i = 0; i < reader.size(); ++i) {
    const cv::Mat bgr = reader.load_bgr(i);
    const ds::TrailResult r = det.Process(bgr);
    const cv::Mat gt = reader.load_trail_mask(i);
    if (baseline.empty()) baseline = ev::BaselineRegion(gt.size());
    const cv::Mat dil = ev::DilateTrailMask(gt, ev::TrailSuccessOptions{});
    const ev::TrailFrameScore s = ev::ScoreTrailFrameDilated(r.RegionImage(), gt, dil);
    if (!s.negative && i >= first_scored) {
      ++n;
      hits += s.hit;
      base_hits += ev::ScoreTrailFrameDilated(baseline, gt, dil).hit;
    }
    if (verbose) {
      std::printf(
          "%4d hit %d in %.2f c (%.0f,%.0f) peak %.4f area %.0f sampled %d seed (%d,%d) n %d\n", i,
          s.hit ? 1 : 0, s.inside_fraction, r.centroid.x, r.centroid.y, r.peak, r.area_px,
          r.appearance.sampled ? 1 : 0, r.appearance.seed.x, r.appearance.seed.y,
          r.appearance.sample_pixels);
    }
    if (verbose && !r.maps.intensity.empty()) {
      // What the agents see: mean of each map inside the ground-truth trail vs outside, over the
      // rows the agents walk (below the image's upper third).
      cv::Mat t80;
      cv::resize(gt, t80, r.maps.intensity.size(), 0, 0, cv::INTER_AREA);
      cv::Mat in = t80 > 127, out = t80 <= 127;
      in.rowRange(0, in.rows / 3).setTo(0);
      out.rowRange(0, out.rows / 3).setTo(0);
      auto ratio = [&](const cv::Mat& m) {
        return cv::mean(m, in)[0] / std::max(1e-6, cv::mean(m, out)[0]);
      };
      std::printf("     trail/other  bu_int %.2f bu_col %.2f walk_int %.2f walk_col %.2f P %.2f\n",
                  ratio(r.maps.intensity), ratio(r.maps.colour), ratio(r.maps.agent_intensity),
                  ratio(r.maps.agent_colour), ratio(r.maps.pheromone));
    }
    if (verbose && !r.maps.features[0].empty()) {
      std::printf("     fmax");
      for (int f = 0; f < 6; ++f) {
        double mx = 0;
        cv::minMaxLoc(r.maps.features[f], nullptr, &mx);
        std::printf(" %.1f", mx);
      }
      std::printf("\n");
    }
    if (!dump.empty() && i >= from && i <= to && (i - from) % every == 0) Dump(dump, i, bgr, r, gt);
  }
  std::printf("%s: hit %.3f baseline %.3f (%d frames)\n", seq.c_str(), n ? double(hits) / n : 0.0,
              n ? double(base_hits) / n : 0.0, n);
  return 0;
}
