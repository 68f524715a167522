// Implementation of the whole-graph integration helpers (see integration_util.h).
#include "integration_util.h"

#include <trailscope/eval/absolute_trajectory_error.h>
#include <trailscope/eval/baseline_region.h>
#include <trailscope/eval/depth_error.h>
#include <trailscope/eval/ground_error.h>
#include <trailscope/eval/mask_metrics.h>
#include <trailscope/eval/mask_resize.h>
#include <trailscope/eval/run_masks.h>
#include <trailscope/eval/trail_success.h>
#include <trailscope/host/graph.h>
#include <trailscope/host/registry.h>
#include <trailscope/records/tum_trajectory.h>
#include <trailscope/trailsim/photo_sequence.h>
#include <trailscope/trailsim/pinhole_camera.h>
#include <trailscope/trailsim/scenario_params.h>
#include <trailscope/trailsim/sequence_reader.h>
#include <trailscope/trailsim/sequence_writer.h>
#include <trailscope/trailsim/world.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace fs = std::filesystem;

namespace trailscope::integration {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
const cv::Size kDetectorSize(80, 60);  // conventions.md: the detector's working size

fs::path CacheRoot() { return fs::path(TRAILSCOPE_BINARY_DIR) / "integration_cache"; }

// Nearest reduction of a mask that was upsampled by nearest from 80x60 (exact for integer factors).
cv::Mat ToDetectorSizeNearest(const cv::Mat& mask) {
  cv::Mat out(kDetectorSize, CV_8U);
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      const int x = static_cast<int>((u + 0.5) * mask.cols / out.cols);
      const int y = static_cast<int>((v + 0.5) * mask.rows / out.rows);
      out.at<uint8_t>(v, u) = mask.at<uint8_t>(y, x) ? 255 : 0;
    }
  return out;
}

// Writes into a private folder and renames it into place, so tests run in parallel (ctest -j) never
// read a half-written sequence; the loser of a race discards its copy.
std::string Publish(const fs::path& dir, const std::function<bool(const std::string&)>& write) {
  const fs::path tmp = dir.string() + ".tmp" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (!write(tmp.string())) return "";
  std::ofstream(tmp / ".complete") << "ok\n";
  fs::rename(tmp, dir, ec);
  if (ec) fs::remove_all(tmp, ec);
  return fs::exists(dir / ".complete") ? dir.string() : "";
}

}  // namespace

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

std::string RunDir(const std::string& name) {
  return (fs::path(TRAILSCOPE_BINARY_DIR) / "integration_runs" / name).string();
}

std::string CachedSequence(const std::string& scenario, uint64_t seed, int frames, int width,
                           int height) {
  const fs::path dir =
      CacheRoot() / (scenario + "_s" + std::to_string(seed) + "_f" + std::to_string(frames) + "_" +
                     std::to_string(width) + "x" + std::to_string(height));
  if (fs::exists(dir / ".complete")) return dir.string();
  const trailsim::World world =
      trailsim::make_world(trailsim::scenario_by_name(scenario), seed, frames);
  const trailscope::PinholeCamera cam = trailsim::camera_for_size(width, height);
  return Publish(dir, [&](const std::string& tmp) {
    return trailsim::write_sequence(world, cam, frames, tmp).ok();
  });
}

std::string CachedPhotoSequence(const std::string& photo, const std::string& mask, uint64_t seed,
                                int frames) {
  const fs::path dir = CacheRoot() / ("photo_" + fs::path(photo).stem().string() + "_s" +
                                      std::to_string(seed) + "_f" + std::to_string(frames));
  if (fs::exists(dir / ".complete")) return dir.string();
  trailsim::PhotoSequenceOptions o;
  o.frames = frames;
  return Publish(dir, [&](const std::string& tmp) {
    return trailsim::write_photo_sequence(photo, mask, tmp, seed, o).ok();
  });
}

RunReport RunConfig(const RunSpec& spec) {
  RunReport out;
  std::error_code ec;
  fs::remove_all(spec.output, ec);
  fs::create_directories(spec.output);
  host::GraphOverrides ov;
  ov.input = spec.input;
  ov.output = spec.output;
  if (spec.seed >= 0) ov.seed = static_cast<uint64_t>(spec.seed);
  ov.sets = spec.sets;
  ov.sets.push_back("out.overlay=false");  // no overlay.mp4: not scored, and slow to encode
  ov.sink_flags["save_masks"] = "true";
  if (spec.save_keyframes) ov.sink_flags["save_keyframes"] = "true";
  host::PluginRegistry reg({});
  host::register_builtins(&reg);
  host::ValidatedGraph g;
  std::vector<host::Diagnostic> diags;
  const std::string file = (fs::path(TRAILSCOPE_SOURCE_DIR) / spec.config).string();
  if (!host::load_graph(file, ov, &reg, &g, &diags)) {
    for (const auto& d : diags) out.error += d.str() + "\n";
    return out;
  }
  host::RunOptions opt;
  opt.summary_path = (fs::path(spec.output) / "summary.json").string();
  opt.realtime = spec.realtime;
  opt.threads = spec.threads;
  opt.profile = spec.profile;
  host::Runner runner(std::move(g), opt);
  if (!runner.configure(&out.error)) return out;
  out.result = runner.run();
  out.ok = out.result.ok;
  out.error = out.result.error;
  return out;
}

HitRates ScoreTrail(const std::string& run_dir, const std::string& seq_dir, int first, int last) {
  HitRates h;
  const eval::RunOutputs run = eval::ReadRunOutputs(run_dir);
  const trailsim::SequenceReader seq(seq_dir);
  cv::Mat baseline;
  int hits = 0, base_hits = 0;
  for (const records::FrameRecord& f : run.frames) {
    if (f.seq < first || (last >= 0 && f.seq > last) || f.seq >= seq.size()) continue;
    const cv::Mat gt = seq.load_trail_mask(static_cast<int>(f.seq));
    if (baseline.empty()) baseline = eval::BaselineRegion(gt.size());
    const cv::Mat dil = eval::DilateTrailMask(gt, eval::TrailSuccessOptions{});
    cv::Mat hyp = eval::ReadHypothesisMask(run_dir, f);
    if (hyp.empty()) hyp = cv::Mat::zeros(gt.size(), CV_8U);
    const eval::TrailFrameScore s = eval::ScoreTrailFrameDilated(hyp, gt, dil);
    if (s.negative) continue;
    const eval::TrailFrameScore b = eval::ScoreTrailFrameDilated(baseline, gt, dil);
    ++h.positive_frames;
    hits += s.hit;
    base_hits += b.hit;
    h.wrong.push_back(!s.hit);
    h.compromised.push_back(f.validation && f.validation->status == ValidationStatus::kCompromised);
    if (f.validation) ++h.validated_frames;
  }
  h.detector = eval::RatioOrNaN(hits, h.positive_frames);
  h.baseline = eval::RatioOrNaN(base_hits, h.positive_frames);
  return h;
}

GroundScores ScoreGround(const std::string& run_dir, const std::string& seq_dir, int first) {
  GroundScores g;
  const eval::RunOutputs run = eval::ReadRunOutputs(run_dir);
  const trailsim::SequenceReader seq(seq_dir);
  std::vector<double> normal, pitch;
  for (const records::FrameRecord& f : run.frames) {
    if (f.seq < first || !f.ground || !f.ground->valid || f.seq >= seq.size()) continue;
    const eval::GroundError e =
        eval::CompareGroundPlanes(f.ground->plane.n, seq.ground(static_cast<int>(f.seq)).n);
    normal.push_back(e.normal_angle_rad * kRadToDeg);
    // The packet's own pitch field, against ground.txt's pitch (conventions.md angle).
    pitch.push_back(std::abs(f.ground->pitch_rad - seq.ground(static_cast<int>(f.seq)).pitch_rad) *
                    kRadToDeg);
  }
  g.frames = static_cast<int>(normal.size());
  g.median_normal_deg = eval::Median(normal);
  g.p95_normal_deg = eval::P95(normal);
  g.median_abs_pitch_deg = eval::Median(pitch);
  g.p95_abs_pitch_deg = eval::P95(pitch);
  return g;
}

ObstacleScores ScoreObstacles(const std::string& run_dir, const std::string& seq_dir, int first) {
  ObstacleScores o;
  const eval::RunOutputs run = eval::ReadRunOutputs(run_dir);
  const trailsim::SequenceReader seq(seq_dir);
  std::vector<double> kf_iou, bt_iou, kf_p, kf_r;
  for (const records::FrameRecord& f : run.frames) {
    if (f.seq < first || f.seq >= seq.size() || !f.trail) continue;
    const cv::Mat saved = cv::imread(eval::ObstacleMaskPath(run_dir, f.seq), cv::IMREAD_GRAYSCALE);
    if (saved.empty() || cv::countNonZero(saved) == 0) {
      // No mask used by the detector on this frame: counts as an empty prediction only when the
      // detector says it used 3-D (else the frame had no mask at all and is not scored).
      continue;
    }
    const cv::Mat pred = ToDetectorSizeNearest(saved);
    const cv::Mat gt =
        eval::ResizeMask(seq.load_obstacle_mask(static_cast<int>(f.seq)), kDetectorSize);
    const eval::MaskScores s = eval::CompareMasks(pred, gt);
    if (!std::isfinite(s.iou)) continue;
    (f.keyframe ? kf_iou : bt_iou).push_back(s.iou);
    if (f.keyframe) kf_p.push_back(s.precision), kf_r.push_back(s.recall);
  }
  o.keyframes = static_cast<int>(kf_iou.size());
  o.between = static_cast<int>(bt_iou.size());
  o.keyframe_iou = eval::ComputeMeanStd(kf_iou).mean;
  o.between_iou = eval::ComputeMeanStd(bt_iou).mean;
  o.keyframe_precision = eval::ComputeMeanStd(kf_p).mean;
  o.keyframe_recall = eval::ComputeMeanStd(kf_r).mean;
  return o;
}

TrajectoryScores ScoreTrajectory(const std::string& run_dir, const std::string& seq_dir) {
  TrajectoryScores t;
  const eval::RunOutputs run = eval::ReadRunOutputs(run_dir);
  t.loss = eval::CountTrackingLoss(eval::TrackingStates(run.frames));
  if (!run.trajectory || run.trajectory->size() < 3) {
    t.reason = "fewer than 3 tracked poses";
    return t;
  }
  const records::Trajectory gt =
      records::ReadTumTrajectory((fs::path(seq_dir) / "groundtruth.txt").string());
  const eval::AteResult ate = eval::ComputeAte(*run.trajectory, gt);
  t.valid = ate.valid;
  t.reason = ate.reason;
  t.ate_fraction = ate.rmse_fraction_of_path;
  t.ate_rmse_m = ate.error.rmse;
  return t;
}

DepthScores ScoreKeyframeDepth(const std::string& run_dir, const std::string& seq_dir) {
  DepthScores d;
  const eval::RunOutputs run = eval::ReadRunOutputs(run_dir);
  const trailsim::SequenceReader seq(seq_dir);
  if (!run.keyframes) return d;
  std::map<int64_t, records::KeyframeRecord> last;  // latest revision per keyframe id
  for (const auto& k : *run.keyframes)
    if (!last.count(k.id) || k.revision >= last[k.id].revision) last[k.id] = k;
  std::vector<double> err, cov, pts;
  for (const auto& [id, k] : last) {
    const fs::path p = fs::path(run_dir) / "keyframes" /
                       (std::to_string(id) + "_" + std::to_string(k.revision) + "_idepth.tiff");
    const cv::Mat idepth = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
    if (idepth.empty() || k.seq >= seq.size()) continue;
    cv::Mat gt = seq.load_depth_m(static_cast<int>(k.seq));
    if (gt.size() != idepth.size()) cv::resize(gt, gt, idepth.size(), 0, 0, cv::INTER_NEAREST);
    const eval::DepthErrorResult e = eval::ComputeDepthError(idepth, gt);
    if (!e.valid) continue;
    err.push_back(e.median_relative_error);
    cov.push_back(e.coverage);
    pts.push_back(static_cast<double>(k.points));
  }
  d.keyframes = static_cast<int>(err.size());
  d.median_relative_error = eval::Median(err);
  d.median_coverage = eval::Median(cov);
  d.median_points = eval::Median(pts);
  return d;
}

}  // namespace trailscope::integration
