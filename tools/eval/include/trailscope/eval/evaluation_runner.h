// The driver of `trailscope eval`: prepares the sequences of an eval file (renders trailsim
// scenarios and photo sequences into a cache), runs every (sequence, config, seed) as a
// `trailscope run --save-masks` subprocess, then a separate SERIAL speed pass (one run per config,
// nothing else running), and computes every metric from the runs' outputs only (frames.jsonl,
// trajectory.txt, masks/, summary.json) with this library. Where the commands run is the
// executor's business (task_executor.h: a local process pool, or Slurm job arrays).
#pragma once

#include <Eigen/Core>
#include <iosfwd>
#include <string>
#include <vector>

#include "trailscope/eval/eval_file.h"
#include "trailscope/eval/task_executor.h"
#include "trailscope/eval/tracking_loss.h"
#include "trailscope/eval/trail_success_evaluator.h"
#include "trailscope/eval/trail_success_summary.h"
#include "trailscope/eval/validator_metrics.h"
#include "trailscope/records/flight_json.h"
#include "trailscope/records/run_records.h"

namespace trailscope::eval {

struct EvaluationOptions {
  std::string output;          // report folder (runs go to <output>/runs, the speed pass to /speed)
  std::string trailscope_exe;  // the `trailscope` binary the renders and runs are made with
  int jobs = 2;                // parallel runs (and renders) of the local executor
  bool quiet = false;          // no progress line
  bool speed_pass = true;      // the serial timing pass
  bool resume = false;         // keep the complete runs of an earlier evaluation into `output`
  bool IsValid(std::string* error) const;
};

// A sequence after preparation: the folder the runs read, or why it was skipped.
struct PreparedSequence {
  EvalSequence spec;
  std::string dir;          // sequence folder (input of the runs and its ground truth)
  bool available = false;   // false: skipped (optional input absent, or preparation failed)
  std::string skip_reason;  // why it was skipped
  int frames = 0;           // frames in the folder
  bool has_trail_gt = false, has_poses = false, has_ground = false, has_obstacles = false;
};

// Every metric of one run, computed from its outputs.
struct RunMetrics {
  int frames = 0;     // frames.jsonl lines
  int keyframes = 0;  // frames scored as keyframes (keyframe_mode)
  // Trail success (needs the sequence's trail_mask/): hypothesis and the fixed baseline, on every
  // frame and on keyframes only.
  bool has_trail = false;
  TrailSuccessSummary trail_all, trail_keyframes, baseline_all, baseline_keyframes;
  std::vector<TrailFrameEvaluation> trail_frames;
  // Depth source: trajectory against groundtruth.txt (Sim(3) ATE, RPE over 1 frame), tracking.
  bool has_tracking = false;  // some frame has a tracking state
  TrackingLossSummary tracking;
  bool has_trajectory = false;    // ATE/RPE computed
  std::string trajectory_reason;  // why not, when the run has tracking but no ATE
  int trajectory_poses = 0;       // associated poses
  double ate_rmse_m = 0, ate_fraction_of_path = 0, rpe_translation_m = 0, rpe_rotation_deg = 0;
  std::vector<Eigen::Vector3d> aligned_estimate, ground_truth;  // for the top-view plot
  // Inverse depth of each keyframe's last revision (keyframes/<id>_<rev>_idepth.tiff, the runs use
  // --save-keyframes) against depth/ (median-scale aligned): means over the compared keyframes.
  int depth_keyframes = 0;
  double depth_relative_error = 0, depth_inverse_error = 0, depth_coverage = 0;
  // Ground plane (frames with a valid estimate) and obstacle masks (masks/<seq>_obstacles.png).
  int ground_frames = 0;
  double ground_normal_deg = 0, ground_abs_pitch_deg = 0;  // means over ground_frames
  int obstacle_frames = 0;
  double obstacle_iou = 0;  // mean IoU over frames where it is defined
  // Validator: `compromised` against wrong hypotheses (non-hits on positive frames).
  bool has_validation = false;
  ValidatorScores validator;
  records::SummaryRecord summary;  // summary.json
};

struct RunResult {
  int sequence = 0, config = 0, seed = 0;  // indices into the spec / the seed value
  std::string dir;                         // run output folder
  bool ok = false;
  std::string error;      // why the run or its evaluation failed (see <dir>/log.txt)
  double wall_s = 0;      // the command's wall time (summary.json's for a kept run)
  bool finished = false;  // ended (ok or not) in this evaluation, or kept
  bool kept = false;      // complete from an earlier evaluation, not run again (--resume)
  RunMetrics metrics;
};

// One closed-loop flight of the evaluation (`trailscope fly`), read back from its flight.json.
struct FlightResult {
  int flight = 0, config = 0, seed = 0;  // indices into spec.flights / spec.configs; graph seed
  std::string dir;                       // the flight's output folder
  bool ok = false;                       // flew to one of its four ends and flight.json was read
  std::string error;
  double wall_s = 0;
  bool finished = false;
  bool kept = false;  // --resume: flight.json of an earlier evaluation
  records::FlightRecord record;
};

struct EvaluationResult {
  EvalSpec spec;
  std::vector<PreparedSequence> sequences;
  std::vector<RunResult> runs;        // every (available sequence, config, seed), in that order
  std::vector<RunResult> speed;       // the serial pass: one run per config (on its first sequence)
  std::vector<FlightResult> flights;  // every (flight, config, seed), in that order
  double wall_s = 0;
  std::string executor;  // "local" or "slurm"
  bool stopped = false;  // a stop request (Ctrl-C) ended it early: runs may be missing
  int failed_runs() const;
  int kept_runs() const;
};

// Computes a run's metrics from its output folder against the sequence's ground truth. Throws
// ReadError / std::runtime_error for unreadable outputs.
RunMetrics EvaluateRun(const std::string& run_dir, const PreparedSequence& sequence,
                       const EvalSpec& spec, bool has_masks);

// The whole evaluation: a plan of renders, runs and speed runs (the runs --resume keeps are left
// out), carried out by `executor` (nullptr = a LocalExecutor of options.jobs), each run scored as
// it ends. Messages (skipped sequences, failed runs) and the progress line go to `log` (nullptr =
// silent). A failed run is recorded, not fatal; the executor's own failures throw.
EvaluationResult RunEvaluation(const EvalSpec& spec, const EvaluationOptions& options,
                               TaskExecutor* executor, std::ostream* log);
EvaluationResult RunEvaluation(const EvalSpec& spec, const EvaluationOptions& options,
                               std::ostream* log);

// The render cache of an evaluation: the eval file's cache:, or <output>/sequences.
std::string CacheFolder(const EvalSpec& spec, const std::string& output);

}  // namespace trailscope::eval
