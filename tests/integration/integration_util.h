// Whole-graph integration helpers: trailsim sequences cached under the build folder, in-process
// graph runs of the shipped configs, and the ground-truth scores of tools/eval on their outputs.
#pragma once

#include <trailscope/eval/run_outputs.h>
#include <trailscope/eval/statistics.h>
#include <trailscope/eval/tracking_loss.h>
#include <trailscope/eval/validator_metrics.h>
#include <trailscope/host/runner.h>

#include <cstdint>
#include <string>
#include <vector>

namespace trailscope::integration {

// Renders (once) and returns the folder of a trailsim sequence:
// TRAILSCOPE_BINARY_DIR/integration_cache/<scenario>_s<seed>_f<frames>_<w>x<h>. A `.complete`
// marker is written last, so an interrupted render is redone.
std::string CachedSequence(const std::string& scenario, uint64_t seed, int frames, int width,
                           int height);

// A 100-frame hovering sequence of a photo (and its mask), cached like CachedSequence.
std::string CachedPhotoSequence(const std::string& photo, const std::string& mask, uint64_t seed,
                                int frames);

struct RunSpec {
  std::string config;             // path relative to the source dir, e.g. "configs/oracle.yaml"
  std::string input;              // sequence folder
  std::string output;             // run folder (recreated)
  std::vector<std::string> sets;  // NODE.PARAM=VALUE
  int64_t seed = -1;              // -1: the config's seed
  bool save_keyframes = false;
  bool realtime = false;  // --realtime: paced at the sequence's frame times, a thread per node
  int threads = 0;        // --threads (0: the default, 1 in replay)
  bool profile = false;   // --profile: the nodes' internal stages in summary.json
};

struct RunReport {
  bool ok = false;
  std::string error;  // graph diagnostics, configure error or run error
  host::RunResult result;
};

// Runs a config (in replay unless spec.realtime) with --save-masks (and no overlay video).
RunReport RunConfig(const RunSpec& spec);

// Trail success over frames [first, last] (inclusive; last < 0 = to the end) of a run.
struct HitRates {
  int positive_frames = 0;
  double detector = 0.0;          // hit rate of the run's hypotheses
  double baseline = 0.0;          // hit rate of the fixed bottom-centre ellipse
  std::vector<bool> wrong;        // per scored positive frame: not a hit
  std::vector<bool> compromised;  // per scored positive frame: validation.status == compromised
  int validated_frames = 0;       // scored positive frames with a validation record
};
HitRates ScoreTrail(const std::string& run_dir, const std::string& seq_dir, int first,
                    int last = -1);

// Ground plane vs ground.txt over the frames with a valid estimate.
struct GroundScores {
  int frames = 0;  // frames with a valid ground estimate
  double median_normal_deg = 0, p95_normal_deg = 0;
  double median_abs_pitch_deg = 0, p95_abs_pitch_deg = 0;
};
GroundScores ScoreGround(const std::string& run_dir, const std::string& seq_dir, int first = 0);

// The detector's 80x60 obstacle mask (masks/<seq>_obstacles.png, reduced back by nearest) vs the
// ground-truth obstacle mask reduced with eval's area rule, split by keyframe / in-between.
struct ObstacleScores {
  int keyframes = 0, between = 0;            // frames scored (with a mask)
  double keyframe_iou = 0, between_iou = 0;  // mean IoU
  double keyframe_precision = 0, keyframe_recall = 0;
};
ObstacleScores ScoreObstacles(const std::string& run_dir, const std::string& seq_dir,
                              int first = 0);

struct TrajectoryScores {
  bool valid = false;
  std::string reason;
  double ate_fraction = 0;  // ATE RMSE after Sim(3) / GT path length
  double ate_rmse_m = 0;
  eval::TrackingLossSummary loss;
};
TrajectoryScores ScoreTrajectory(const std::string& run_dir, const std::string& seq_dir);

// Median over the final keyframe revisions of the per-keyframe median relative depth error
// (monocular scale alignment) and coverage; needs save_keyframes.
struct DepthScores {
  int keyframes = 0;
  double median_relative_error = 0;
  double median_coverage = 0;
  double median_points = 0;
};
DepthScores ScoreKeyframeDepth(const std::string& run_dir, const std::string& seq_dir);

std::string RunDir(const std::string& name);  // TRAILSCOPE_BINARY_DIR/integration_runs/<name>

int EnvInt(const char* name, int fallback);

}  // namespace trailscope::integration
