// The long acceptance measurements of issues 4-7 (not a test: scripts/measure_integration.sh).
//   trailscope_integration_measure detector SCENARIO FRAMES SEEDS W H
//   trailscope_integration_measure oracle SCENARIO FRAMES W H [NODE.PARAM=VALUE ...]
//   trailscope_integration_measure distractors FRAMES SEEDS W H [CONFIG[,NODE.PARAM=VALUE...] ...]
//     (e.g. configs/oracle.yaml,detector.use_3d=false: the original detector inside a 3-D graph, so
//     the validator judges the 2-D answer)
//   trailscope_integration_measure slam CONFIG SCENARIO FRAMES W H
//   trailscope_integration_measure photos
// Prints one line per run and mean ± std (sample std) over seeds.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "integration_util.h"
#include "shared_data.h"

namespace ti = trailscope::integration;
namespace ev = trailscope::eval;
namespace fs = std::filesystem;

namespace {

constexpr int kLearningFrames = 50;

std::string Tag(const std::string& config) { return fs::path(config).stem().string(); }

// A distractors config argument: "configs/x.yaml" or "configs/x.yaml,node.param=value,...".
struct ConfigArg {
  std::string path, tag;
  std::vector<std::string> sets;
};
ConfigArg ParseConfigArg(const std::string& arg) {
  std::vector<std::string> parts;
  std::stringstream in(arg);
  for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
  ConfigArg c;
  c.path = parts.empty() ? arg : parts.front();
  c.tag = Tag(c.path);
  for (size_t i = 1; i < parts.size(); ++i) {
    c.sets.push_back(parts[i]);
    c.tag += "+" + parts[i];
  }
  std::replace(c.tag.begin(), c.tag.end(), '=', '-');
  return c;
}

bool Run(const std::string& config, const std::string& seq, const std::string& name,
         const std::vector<std::string>& sets = {}, bool keyframes = false) {
  ti::RunSpec s;
  s.config = config, s.input = seq, s.output = ti::RunDir(name), s.sets = sets;
  s.save_keyframes = keyframes;
  const ti::RunReport r = ti::RunConfig(s);
  if (!r.ok) std::cout << name << ": RUN FAILED: " << r.error << "\n";
  return r.ok;
}

std::string MS(const std::vector<double>& v) {
  const ev::MeanStd m = ev::ComputeMeanStd(v);
  return std::to_string(m.mean) + " ± " + std::to_string(m.std) + " (n=" + std::to_string(m.count) +
         ")";
}

int Detector(const std::string& scenario, int frames, int seeds, int w, int h) {
  std::vector<double> det, base;
  for (int s = 1; s <= seeds; ++s) {
    const std::string seq = ti::CachedSequence(scenario, s, frames, w, h);
    const std::string name = "m_orig_" + scenario + "_" + std::to_string(s);
    if (!Run("configs/original_detector.yaml", seq, name)) continue;
    const ti::HitRates r = ti::ScoreTrail(ti::RunDir(name), seq, kLearningFrames);
    std::cout << "original_detector " << scenario << " seed " << s << ": hit " << r.detector
              << " baseline " << r.baseline << " (" << r.positive_frames << " frames)\n";
    det.push_back(r.detector), base.push_back(r.baseline);
  }
  std::cout << "original_detector " << scenario << " " << frames << "f " << w << "x" << h
            << ": hit " << MS(det) << " baseline " << MS(base) << "\n";
  return 0;
}

int Oracle(const std::string& scenario, int frames, int w, int h,
           const std::vector<std::string>& sets) {
  const std::string seq = ti::CachedSequence(scenario, 1, frames, w, h);
  std::string label;
  for (const auto& s : sets) label += s + " ";
  if (!Run("configs/oracle.yaml", seq, "m_oracle", sets, true)) return 1;
  const ti::DepthScores d = ti::ScoreKeyframeDepth(ti::RunDir("m_oracle"), seq);
  std::cout << "oracle keyframe depth: keyframes " << d.keyframes << " median rel err "
            << d.median_relative_error << " coverage " << d.median_coverage << "\n";
  const ti::GroundScores g = ti::ScoreGround(ti::RunDir("m_oracle"), seq);
  const ti::ObstacleScores o = ti::ScoreObstacles(ti::RunDir("m_oracle"), seq);
  std::cout << "oracle " << scenario << " " << frames << "f " << w << "x" << h << " [" << label
            << "]: ground frames " << g.frames << " normal median " << g.median_normal_deg
            << " p95 " << g.p95_normal_deg << " deg, |pitch| median " << g.median_abs_pitch_deg
            << " p95 " << g.p95_abs_pitch_deg << " deg; IoU@80x60 keyframes " << o.keyframe_iou
            << " (n=" << o.keyframes << ", P " << o.keyframe_precision << " R " << o.keyframe_recall
            << ") in-between " << o.between_iou << " (n=" << o.between << ")\n";
  return 0;
}

int Distractors(int frames, int seeds, int w, int h, std::vector<std::string> args) {
  if (args.empty()) args = {"configs/original_detector.yaml", "configs/oracle.yaml"};
  std::vector<ConfigArg> configs;
  for (const std::string& a : args) configs.push_back(ParseConfigArg(a));
  std::vector<std::vector<double>> hit(configs.size());
  std::vector<std::vector<double>> prec(configs.size()), rec(configs.size());
  std::vector<double> base;
  for (int s = 1; s <= seeds; ++s) {
    const std::string seq = ti::CachedSequence("distractors", s, frames, w, h);
    for (size_t c = 0; c < configs.size(); ++c) {
      const std::string name = "m_dist_" + configs[c].tag + "_" + std::to_string(s);
      if (!Run(configs[c].path, seq, name, configs[c].sets)) continue;
      const ti::HitRates r = ti::ScoreTrail(ti::RunDir(name), seq, kLearningFrames);
      std::vector<ev::ValidatorFrame> vf;
      for (size_t i = 0; i < r.wrong.size(); ++i) vf.push_back({r.compromised[i], r.wrong[i]});
      const ev::ValidatorScores v = ev::ScoreValidator(vf);
      std::cout << "distractors seed " << s << " " << configs[c].tag << ": hit " << r.detector
                << " baseline " << r.baseline << " validator compromised " << v.compromised
                << " wrong " << v.wrong << " both " << v.compromised_and_wrong << " precision "
                << v.precision << " recall " << v.recall << "\n";
      hit[c].push_back(r.detector);
      if (c == 0) base.push_back(r.baseline);
      if (r.validated_frames > 0 && (v.compromised > 0 || v.wrong > 0)) {
        prec[c].push_back(v.precision), rec[c].push_back(v.recall);
      }
    }
  }
  for (size_t c = 0; c < configs.size(); ++c) {
    std::cout << "distractors " << frames << "f " << w << "x" << h << " " << configs[c].tag
              << ": hit " << MS(hit[c]);
    // Validator precision/recall over the seeds where it said compromised or the hypothesis was
    // wrong, in graphs that have a validator.
    if (!prec[c].empty())
      std::cout << "; validator precision " << MS(prec[c]) << " recall " << MS(rec[c]);
    std::cout << "\n";
  }
  std::cout << "distractors baseline: " << MS(base) << "\n";
  return 0;
}

int Slam(const std::string& config, const std::string& scenario, int frames, int w, int h) {
  const std::string seq = ti::CachedSequence(scenario, 1, frames, w, h);
  const std::string name = "m_" + Tag(config) + "_" + scenario;
  if (!Run(config, seq, name, {}, true)) return 1;
  const ti::TrajectoryScores t = ti::ScoreTrajectory(ti::RunDir(name), seq);
  const ti::DepthScores d = ti::ScoreKeyframeDepth(ti::RunDir(name), seq);
  const ti::GroundScores g = ti::ScoreGround(ti::RunDir(name), seq);
  const ti::ObstacleScores o = ti::ScoreObstacles(ti::RunDir(name), seq);
  const ti::HitRates r = ti::ScoreTrail(ti::RunDir(name), seq, kLearningFrames);
  Run("configs/original_detector.yaml", seq, name + "_orig");
  const ti::HitRates r0 = ti::ScoreTrail(ti::RunDir(name + "_orig"), seq, kLearningFrames);
  std::cout << Tag(config) << " " << scenario << " " << frames << "f " << w << "x" << h << ": ATE "
            << 100 * t.ate_fraction << "% of path (rmse " << t.ate_rmse_m << " m, "
            << (t.valid ? "valid" : t.reason) << "); tracking ok " << t.loss.ok_frames << " lost "
            << t.loss.lost_frames << " init " << t.loss.initializing_frames << " loss events "
            << t.loss.loss_events << "; keyframes " << d.keyframes << " depth median rel err "
            << d.median_relative_error << " coverage " << d.median_coverage << " points "
            << d.median_points << "; ground frames " << g.frames << " normal median "
            << g.median_normal_deg << " |pitch| median " << g.median_abs_pitch_deg << "; IoU kf "
            << o.keyframe_iou << " between " << o.between_iou << "; hit " << r.detector
            << " vs original " << r0.detector << " baseline " << r.baseline << "\n";
  return 0;
}

int Photos() {
  const fs::path dir = trailscope::testing::shared_data("trail_images");
  if (!fs::exists(dir)) {
    std::cout << "photos: " << dir << " absent, skipped\n";
    return 0;
  }
  std::vector<fs::path> photos;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".jpg") photos.push_back(e.path());
  std::sort(photos.begin(), photos.end());
  std::vector<double> det, base;
  for (const auto& p : photos) {
    const fs::path mask = dir / (p.stem().string() + "_trail.png");
    if (!fs::exists(mask)) continue;
    const std::string seq = ti::CachedPhotoSequence(p.string(), mask.string(), 1, 100);
    const std::string name = "m_photo_" + p.stem().string();
    if (!Run("configs/original_detector.yaml", seq, name)) continue;
    const ti::HitRates r = ti::ScoreTrail(ti::RunDir(name), seq, 90, 99);
    std::cout << "photo " << p.filename().string() << ": last-10 hit " << r.detector << " baseline "
              << r.baseline << "\n";
    det.push_back(r.detector), base.push_back(r.baseline);
  }
  std::cout << "photos: last-10 hit " << MS(det) << " baseline " << MS(base) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> a(argv + 1, argv + argc);
  auto I = [&](size_t i) { return std::stoi(a.at(i)); };
  try {
    if (a.empty()) throw std::invalid_argument("no mode");
    if (a[0] == "detector") return Detector(a.at(1), I(2), I(3), I(4), I(5));
    if (a[0] == "oracle")
      return Oracle(a.at(1), I(2), I(3), I(4), std::vector<std::string>(a.begin() + 5, a.end()));
    if (a[0] == "distractors")
      return Distractors(I(1), I(2), I(3), I(4), std::vector<std::string>(a.begin() + 5, a.end()));
    if (a[0] == "slam") return Slam(a.at(1), a.at(2), I(3), I(4), I(5));
    if (a[0] == "photos") return Photos();
    throw std::invalid_argument("unknown mode " + a[0]);
  } catch (const std::exception& e) {
    std::cerr << "trailscope_integration_measure: " << e.what()
              << "\nsee the header of tools/diagnostics/measure_integration.cpp for usage\n";
    return 2;
  }
}
