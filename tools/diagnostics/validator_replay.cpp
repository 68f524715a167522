// Developer diagnostic of the validator's appearance check (issue 14; built, not registered as a
// test): replays validator::AppearanceCheck on the outputs of a `trailscope run --save-masks`
// and scores its verdicts against the hit rule, so that a change of the check can be measured on
// many runs and many check seeds without running depth and the detector again.
//
//   trailscope_validator_replay [--from 50] [--seed N | --graph-seed 7] [--set key=value ...]
//                               [--draw DIR] [-v] RUN_DIR=SEQ_DIR ...
//
// Per frame: the frame from SEQ_DIR; the hypothesis is RUN_DIR/masks/<frame>_trail.png brought to
// the detector grid (80x60, area mean) and thresholded by the validator core's TrailRegion, as the
// node does with the detector's field; the obstacles are RUN_DIR/masks/<frame>_obstacles.png at
// 80x60; the horizon is that of the frame's valid ground plane in RUN_DIR/frames.jsonl. A flag is
// the check's `disagrees`; a wrong frame is a hypothesis that misses by the hit rule, counted over
// every scored frame (frames from --from with a trail), judged or not, so recall is that of eval's
// validator metric. The check's
// seed is node_seed(graph seed, "validator") as in a run of the config (--graph-seed, default 7),
// or --seed raw. Keys of --set: min_agreement, margin, consider_hypothesis,
// offer_without_memory, min_memory_similarity, memory_learns_when_lost, switch_margin,
// memory_weight, memory_rate. --draw DIR: DIR/<run>_<frame>.png for every flagged frame: the frame,
// the hypothesis's outline (green), the check's trail region's (red) and the ground-truth trail's
// (blue).
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "trailscope/eval/trail_success.h"
#include "trailscope/host/runner.h"
#include "trailscope/records/frames_jsonl.h"
#include "trailscope/trailsim/sequence_reader.h"
#include "trailscope/validator/appearance_check.h"
#include "trailscope/validator/validator.h"

using namespace trailscope;

namespace {

bool Set(validator::AppearanceCheckOptions& o, const std::string& key, double x) {
  if (key == "min_agreement")
    o.min_agreement = x;
  else if (key == "margin")
    o.margin = x;
  else if (key == "consider_hypothesis")
    o.consider_hypothesis = x != 0;
  else if (key == "offer_without_memory")
    o.offer_without_memory = x != 0;
  else if (key == "min_memory_similarity")
    o.min_memory_similarity = x;
  else if (key == "memory_learns_when_lost")
    o.memory_learns_when_lost = x != 0;
  else if (key == "switch_margin")
    o.wedge.tracker.switch_margin = x;
  else if (key == "memory_weight")
    o.wedge.score.memory_weight = x;
  else if (key == "memory_rate")
    o.wedge.tracker.memory_rate = x;
  else
    return false;
  return true;
}

struct Counts {
  int scored = 0, judged = 0, wrong = 0, flagged = 0, true_flags = 0, node_compromised = 0;
  void Add(const Counts& c) {
    scored += c.scored, judged += c.judged, wrong += c.wrong, flagged += c.flagged,
        true_flags += c.true_flags;
    node_compromised += c.node_compromised;
  }
  void Print(const std::string& name) const {
    std::printf(
        "%-28s scored %4d judged %4d wrong %4d flagged %4d true %4d recall %.3f precision %.3f"
        " (node compromised %d)\n",
        name.c_str(), scored, judged, wrong, flagged, true_flags,
        true_flags / std::max(1.0, double(wrong)), true_flags / std::max(1.0, double(flagged)),
        node_compromised);
  }
};

std::string Base(const std::string& dir) {
  const size_t s = dir.find_last_of('/');
  return s == std::string::npos ? dir : dir.substr(s + 1);
}

void Outline(cv::Mat& image, const cv::Mat& mask, const cv::Scalar& colour) {
  cv::Mat m;
  cv::resize(mask != 0, m, image.size(), 0, 0, cv::INTER_NEAREST);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(image, contours, -1, colour, 2);
}

void Draw(const std::string& prefix, int frame, const cv::Mat& bgr, const cv::Mat& hypothesis,
          const cv::Mat& check_region, const cv::Mat& gt) {
  cv::Mat image = bgr.clone();
  Outline(image, gt, {255, 0, 0});
  Outline(image, hypothesis, {0, 255, 0});
  Outline(image, check_region, {0, 0, 255});
  char name[32];
  std::snprintf(name, sizeof name, "_%06d.png", frame);
  cv::imwrite(prefix + name, image);
}

}  // namespace

int main(int argc, char** argv) {
  int from = 50;
  uint64_t seed = 0;
  bool raw_seed = false;
  uint64_t graph_seed = 7;
  validator::AppearanceCheckOptions options;
  std::vector<std::pair<std::string, std::string>> runs;
  std::string draw;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--from" && i + 1 < argc) {
      from = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10), raw_seed = true;
    } else if (a == "--graph-seed" && i + 1 < argc) {
      graph_seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "-v") {
      verbose = true;
    } else if (a == "--draw" && i + 1 < argc) {
      draw = argv[++i];
    } else if (a == "--set" && i + 1 < argc) {
      const std::string kv = argv[++i];
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || !Set(options, kv.substr(0, eq), std::atof(&kv[eq + 1]))) {
        std::fprintf(stderr, "unknown --set %s\n", kv.c_str());
        return 2;
      }
    } else if (a.find('=') != std::string::npos && a[0] != '-') {
      runs.emplace_back(a.substr(0, a.find('=')), a.substr(a.find('=') + 1));
    } else {
      std::fprintf(stderr, "unknown argument %s (usage: see the head of validator_replay.cpp)\n",
                   a.c_str());
      return 2;
    }
  }
  if (runs.empty()) {
    std::fprintf(stderr, "no RUN_DIR=SEQ_DIR given\n");
    return 2;
  }
  if (!raw_seed) seed = host::node_seed(graph_seed, "validator");
  const validator::Validator core{validator::ValidatorOptions{}};
  const cv::Size grid(80, 60);  // the detector's field grid
  Counts all;
  for (const auto& [run, dir] : runs) {
    trailsim::SequenceReader seq(dir);
    std::vector<records::FrameRecord> records;
    try {
      records = records::ReadFramesJsonl(run + "/frames.jsonl");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    validator::AppearanceCheck check(options, seed);
    Counts c;
    for (int i = 0; i < seq.size(); ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "/masks/%06d_trail.png", i);
      const cv::Mat saved = cv::imread(run + name, cv::IMREAD_GRAYSCALE);
      if (saved.empty()) {
        std::fprintf(stderr, "%s%s: missing (run with --save-masks)\n", run.c_str(), name);
        return 2;
      }
      cv::Mat field;
      cv::resize(saved, field, grid, 0, 0, cv::INTER_AREA);
      field.convertTo(field, CV_32F, 1.0 / 255.0);
      const cv::Mat hypothesis = core.TrailRegion(field);
      std::snprintf(name, sizeof name, "/masks/%06d_obstacles.png", i);
      cv::Mat obstacles = cv::imread(run + name, cv::IMREAD_GRAYSCALE);
      if (!obstacles.empty()) {
        cv::resize(obstacles, obstacles, grid, 0, 0, cv::INTER_AREA);
        obstacles = obstacles > 0;
      }
      double horizon = trail_wedge::WedgeTracker::kNoHorizon;
      const records::FrameRecord* rec =
          i < static_cast<int>(records.size()) && records[i].seq == i ? &records[i] : nullptr;
      if (rec && rec->ground && rec->ground->valid) horizon = rec->ground->horizon_row;
      const cv::Mat bgr = seq.load_bgr(i);
      const validator::AppearanceVerdict v = check.Judge(bgr, hypothesis, obstacles, horizon);
      if (i < from) continue;
      const cv::Mat gt = seq.load_trail_mask(i);
      const eval::TrailFrameScore s = eval::ScoreTrailFrame(saved, gt);
      if (s.negative) continue;
      ++c.scored;
      c.wrong += !s.hit;
      c.node_compromised +=
          rec && rec->validation && rec->validation->status == ValidationStatus::kCompromised;
      if (verbose && v.lost)
        std::printf(
            "  %d lost: memory similarity %.2f, wedge apex (%.0f,%.0f) bottom [%.0f,%.0f]\n", i,
            v.score.memory_similarity, v.wedge.apex_u, v.wedge.apex_v, v.wedge.bottom_left,
            v.wedge.bottom_right);
      if (!v.judged) continue;
      if (!draw.empty() && v.disagrees) Draw(draw + "/" + Base(run), i, bgr, saved, v.region, gt);
      ++c.judged;
      c.flagged += v.disagrees;
      c.true_flags += v.disagrees && !s.hit;
      if (verbose && v.disagrees)
        std::printf(
            "  %d %s agreement %.2f check %.3f hypothesis %.3f ratio %.2f%s | obst %.2f "
            "mem %.2f rar %.2f L %.2f R %.2f apex (%.0f,%.0f) bottom [%.0f,%.0f] hz %.0f\n",
            i, s.hit ? "FALSE" : "true ", v.agreement, v.evidence, v.hypothesis_evidence,
            v.evidence / std::max(1e-9, v.hypothesis_evidence),
            v.hypothesis_offered ? "" : " (not offered)", v.score.obstacle_excess,
            v.score.memory_similarity, v.score.rarity, v.score.left, v.score.right, v.wedge.apex_u,
            v.wedge.apex_v, v.wedge.bottom_left, v.wedge.bottom_right, horizon);
    }
    c.Print(Base(run));
    std::fflush(stdout);
    all.Add(c);
  }
  all.Print("ALL");
  return 0;
}
