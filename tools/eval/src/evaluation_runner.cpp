// The evaluation driver (evaluation_runner.h).
#include "trailscope/eval/evaluation_runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <thread>

#include "trailscope/eval/absolute_trajectory_error.h"
#include "trailscope/eval/depth_error.h"
#include "trailscope/eval/ground_error.h"
#include "trailscope/eval/local_executor.h"
#include "trailscope/eval/mask_metrics.h"
#include "trailscope/eval/mask_resize.h"
#include "trailscope/eval/relative_pose_error.h"
#include "trailscope/eval/run_completeness.h"
#include "trailscope/eval/run_masks.h"
#include "trailscope/eval/run_outputs.h"
#include "trailscope/eval/sequence_cache.h"
#include "trailscope/eval/statistics.h"
#include "trailscope/records/keyframes_jsonl.h"
#include "trailscope/records/sequence_layout.h"
#include "trailscope/records/summary_json.h"
#include "trailscope/records/tum_trajectory.h"
#include "trailscope/trailsim/sequence_reader.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr double kRadToDeg = 180.0 / M_PI;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// Runs fn(0..n-1) on `jobs` threads (each index once).
void ParallelFor(int n, int jobs, const std::function<void(int)>& fn) {
  std::atomic<int> next{0};
  std::vector<std::thread> workers;
  const int count = std::max(1, std::min(jobs, n));
  for (int w = 0; w < count; ++w)
    workers.emplace_back([&] {
      for (int i = next++; i < n; i = next++) fn(i);
    });
  for (auto& t : workers) t.join();
}

// Reads a prepared sequence folder: frame count and which ground truth it has.
void ReadPreparedSequence(PreparedSequence* out) {
  try {
    trailsim::SequenceReader reader(out->dir);
    out->frames = reader.size();
    out->has_trail_gt = reader.has_trail_mask();
    out->has_poses = reader.has_poses();
    out->has_ground = reader.has_ground();
    out->has_obstacles = reader.has_obstacle_mask();
    out->available = true;
  } catch (const std::exception& e) {
    out->available = false;
    out->skip_reason = std::string("cannot read the sequence: ") + e.what();
  }
}

// Keyframe depth maps and clouds are large (1.8 GB for a 300-frame depth_lsd run at 640x480):
// once scored, keep only what the depth metric reads, the last revision's inverse depth of each
// keyframe (≈ 40 MB there), so that --resume scores a kept run exactly as before.
void PruneScoredKeyframes(const std::string& run_dir) {
  const fs::path dir = fs::path(run_dir) / "keyframes";
  if (!fs::is_directory(dir)) return;
  std::set<std::string> keep;
  const fs::path records = fs::path(run_dir) / "keyframes.jsonl";
  if (fs::exists(records)) {
    std::map<int64_t, int64_t> last;
    for (const auto& k : records::ReadKeyframesJsonl(records.string()))
      if (!last.count(k.id) || last[k.id] <= k.revision) last[k.id] = k.revision;
    for (const auto& [id, revision] : last)
      keep.insert(std::to_string(id) + "_" + std::to_string(revision) + "_idepth.tiff");
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (!keep.count(e.path().filename().string())) fs::remove_all(e.path(), ec);
}

// argv of one `trailscope run` of the evaluation.
std::vector<std::string> RunArguments(const std::string& exe, const EvalSpec& spec,
                                      const EvalConfig& cfg, const std::string& input,
                                      const std::string& output, int seed, bool save_masks) {
  std::vector<std::string> args = {exe,       "run",    cfg.path,
                                   "--input", input,    "--output",
                                   output,    "--seed", std::to_string(seed),
                                   "--quiet"};
  if (save_masks) {  // the evaluated runs; the speed pass writes neither
    args.push_back("--save-masks");
    args.push_back("--save-keyframes");
  } else {
    args.push_back("--profile");  // the speed pass: the nodes' stages for the report's plot
  }
  for (const auto& s : cfg.set) {
    args.push_back("--set");
    args.push_back(s);
  }
  for (const auto& dir : spec.plugin_paths) {
    args.push_back("--plugin-path");
    args.push_back(dir);
  }
  return args;
}

// argv of one `trailscope fly` of the evaluation (a closed-loop flight, issue 21).
std::vector<std::string> FlyArguments(const std::string& exe, const EvalSpec& spec,
                                      const EvalConfig& cfg, const EvalFlight& f,
                                      const std::string& output, int seed) {
  char length[32];
  std::snprintf(length, sizeof length, "%.17g", f.length_m);
  std::vector<std::string> args = {exe,
                                   "fly",
                                   cfg.path,
                                   "--scenario",
                                   f.scenario,
                                   "--seed",
                                   std::to_string(f.seed),
                                   "--length",
                                   length,
                                   "--size",
                                   std::to_string(f.width) + "x" + std::to_string(f.height),
                                   "--seed-graph",
                                   std::to_string(seed),
                                   "--output",
                                   output,
                                   "--quiet"};
  for (const auto& s : cfg.set) {
    args.push_back("--set");
    args.push_back(s);
  }
  for (const auto& dir : spec.plugin_paths) {
    args.push_back("--plugin-path");
    args.push_back(dir);
  }
  return args;
}

// Reads a flight's end from its folder; false with the reason when it cannot.
bool ReadFlight(FlightResult* f) {
  try {
    f->record = records::ReadFlightJson((fs::path(f->dir) / "flight.json").string());
    f->ok = true;
  } catch (const std::exception& e) {
    f->ok = false;
    f->error = std::string("reading flight.json failed: ") + e.what();
  }
  return f->ok;
}

double MeanOf(const std::vector<double>& v) { return ComputeMeanStd(v).mean; }

}  // namespace

bool EvaluationOptions::IsValid(std::string* error) const {
  if (output.empty()) return *error = "no output folder", false;
  if (trailscope_exe.empty()) return *error = "no trailscope executable", false;
  if (jobs < 1 || jobs > 256) return *error = "jobs must be in [1, 256]", false;
  return true;
}

int EvaluationResult::failed_runs() const {
  int n = 0;
  for (const auto& r : runs) n += r.ok ? 0 : 1;
  for (const auto& r : speed) n += r.ok ? 0 : 1;
  for (const auto& f : flights) n += f.ok ? 0 : 1;
  return n;
}

int EvaluationResult::kept_runs() const {
  int n = 0;
  for (const auto& r : runs) n += r.kept ? 1 : 0;
  for (const auto& r : speed) n += r.kept ? 1 : 0;
  for (const auto& f : flights) n += f.kept ? 1 : 0;
  return n;
}

RunMetrics EvaluateRun(const std::string& run_dir, const PreparedSequence& sequence,
                       const EvalSpec& spec, bool has_masks) {
  RunMetrics m;
  const RunOutputs run = ReadRunOutputs(run_dir);
  const trailsim::SequenceReader gt(sequence.dir);
  m.frames = static_cast<int>(run.frames.size());
  if (run.summary) m.summary = *run.summary;
  auto in_sequence = [&](int64_t seq) { return seq >= 0 && seq < gt.size(); };
  auto is_keyframe = [&](const records::FrameRecord& f) {
    return spec.keyframe_mode == KeyframeMode::kRun ? f.keyframe : f.seq % spec.keyframe_every == 0;
  };
  // Trail success and the validator score the frames from first_scored_frame on.
  auto scored = [&](int64_t seq) { return in_sequence(seq) && seq >= spec.first_scored_frame; };
  for (const auto& f : run.frames) m.keyframes += scored(f.seq) && is_keyframe(f) ? 1 : 0;

  // Trail success (conventions.md rule) of the hypothesis and the fixed baseline.
  if (has_masks && gt.has_trail_mask()) {
    TrailSuccessEvaluator evaluator;
    for (const auto& f : run.frames) {
      if (!scored(f.seq)) continue;
      evaluator.Process(f.seq, is_keyframe(f), ReadHypothesisMask(run_dir, f),
                        gt.load_trail_mask(static_cast<int>(f.seq)));
    }
    using S = TrailSuccessEvaluator::Source;
    using F = TrailSuccessEvaluator::FrameSet;
    m.has_trail = true;
    m.trail_all = evaluator.Summarize(S::kHypothesis, F::kAll);
    m.trail_keyframes = evaluator.Summarize(S::kHypothesis, F::kKeyframes);
    m.baseline_all = evaluator.Summarize(S::kBaseline, F::kAll);
    m.baseline_keyframes = evaluator.Summarize(S::kBaseline, F::kKeyframes);
    m.trail_frames = evaluator.frames();
    // Validator: compromised vs wrong, over the frames that were scored.
    std::vector<bool> compromised_all = CompromisedFlags(run.frames);
    std::vector<TrailFrameScore> scores;
    std::vector<bool> compromised;
    for (size_t i = 0; i < run.frames.size(); ++i) {
      if (run.frames[i].validation) m.has_validation = true;
      if (!scored(run.frames[i].seq)) continue;
      compromised.push_back(compromised_all[i]);
    }
    for (const auto& e : m.trail_frames) scores.push_back(e.hypothesis);
    if (m.has_validation)
      m.validator = ScoreValidator(ValidatorFramesFromScores(scores, compromised));
  }

  // Depth source: tracking states, trajectory against ground truth.
  const auto states = TrackingStates(run.frames);
  for (const auto& s : states) m.has_tracking = m.has_tracking || s.has_value();
  if (m.has_tracking) {
    m.tracking = CountTrackingLoss(states);
    const fs::path gt_path = fs::path(sequence.dir) / records::kSequenceGroundTruthFile;
    if (!gt.has_poses() || !fs::exists(gt_path)) {
      m.trajectory_reason = "no groundtruth.txt";
    } else if (!run.trajectory || run.trajectory->size() < 3) {
      m.trajectory_reason = "fewer than 3 tracked poses";
    } else {
      const records::Trajectory truth = records::ReadTumTrajectory(gt_path.string());
      const AteResult ate = ComputeAte(*run.trajectory, truth);
      const RpeResult rpe = ComputeRpe(*run.trajectory, truth);
      if (!ate.valid) {
        m.trajectory_reason = ate.reason;
      } else {
        m.has_trajectory = true;
        m.trajectory_poses = static_cast<int>(ate.pairs.size());
        m.ate_rmse_m = ate.error.rmse;
        m.ate_fraction_of_path = ate.rmse_fraction_of_path;
        m.rpe_translation_m = rpe.valid ? rpe.translation.rmse : NAN;
        m.rpe_rotation_deg = rpe.valid ? rpe.rotation_rad.rmse * kRadToDeg : NAN;
        m.aligned_estimate = ate.aligned_estimate;
        m.ground_truth = ate.ground_truth;
      }
    }
  }

  // Keyframe depth against depth/: the last revision of each keyframe.
  if (has_masks && gt.has_depth() && run.keyframes) {
    std::map<int64_t, const records::KeyframeRecord*> last;
    for (const auto& k : *run.keyframes)
      if (!last.count(k.id) || last[k.id]->revision <= k.revision) last[k.id] = &k;
    std::vector<double> rel, inv, cov;
    for (const auto& [id, k] : last) {
      if (!in_sequence(k->seq)) continue;
      const fs::path p = fs::path(run_dir) / "keyframes" /
                         (std::to_string(id) + "_" + std::to_string(k->revision) + "_idepth.tiff");
      if (!fs::exists(p)) continue;
      const cv::Mat idepth = cv::imread(p.string(), cv::IMREAD_UNCHANGED);
      const cv::Mat depth = gt.load_depth_m(static_cast<int>(k->seq));
      if (idepth.empty() || idepth.type() != CV_32FC1 || idepth.size() != depth.size()) continue;
      const DepthErrorResult e = ComputeDepthError(idepth, depth);
      cov.push_back(e.coverage);
      if (!e.valid) continue;
      rel.push_back(e.median_relative_error);
      inv.push_back(e.median_inverse_depth_error);
    }
    m.depth_keyframes = static_cast<int>(rel.size());
    m.depth_relative_error = MeanOf(rel);
    m.depth_inverse_error = MeanOf(inv);
    m.depth_coverage = MeanOf(cov);
  }

  // Ground plane and obstacle masks.
  std::vector<double> normal_deg, pitch_deg, iou;
  bool has_ground_stage = false;
  for (const auto& f : run.frames) has_ground_stage = has_ground_stage || f.ground.has_value();
  for (const auto& f : run.frames) {
    if (!in_sequence(f.seq)) continue;
    const int i = static_cast<int>(f.seq);
    if (gt.has_ground() && f.ground && f.ground->valid && f.ground->plane.n.norm() > 0) {
      const GroundError e = CompareGroundPlanes(f.ground->plane.n, gt.ground(i).n);
      normal_deg.push_back(e.normal_angle_rad * kRadToDeg);
      pitch_deg.push_back(e.abs_pitch_error_rad * kRadToDeg);
    }
    // Only pipelines with a ground/obstacle stage (some frame has a `ground` record): the 2-D
    // detector writes an empty obstacle mask, which is no estimate to score.
    if (has_masks && gt.has_obstacle_mask() && has_ground_stage) {
      const std::string p = ObstacleMaskPath(run_dir, f.seq);
      if (fs::exists(p)) {
        cv::Mat predicted = ReadMask(p);
        const cv::Mat truth = gt.load_obstacle_mask(i);
        if (predicted.size() != truth.size()) predicted = ResizeMask(predicted, truth.size());
        const MaskScores s = CompareMasks(predicted, truth);
        ++m.obstacle_frames;
        iou.push_back(s.iou);
      }
    }
  }
  m.ground_frames = static_cast<int>(normal_deg.size());
  m.ground_normal_deg = MeanOf(normal_deg);
  m.ground_abs_pitch_deg = MeanOf(pitch_deg);
  m.obstacle_iou = MeanOf(iou);
  return m;
}

std::string CacheFolder(const EvalSpec& spec, const std::string& output) {
  return spec.cache.empty() ? (fs::path(output) / "sequences").string() : spec.cache;
}

EvaluationResult RunEvaluation(const EvalSpec& spec, const EvaluationOptions& options,
                               std::ostream* log) {
  LocalExecutor local(options.jobs);
  return RunEvaluation(spec, options, &local, log);
}

EvaluationResult RunEvaluation(const EvalSpec& spec, const EvaluationOptions& options,
                               TaskExecutor* executor, std::ostream* log) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("RunEvaluation: " + error);
  LocalExecutor local(options.jobs);
  if (!executor) executor = &local;
  const auto start = Clock::now();
  EvaluationResult result;
  result.spec = spec;
  result.executor = executor->Name();
  const std::string cache = CacheFolder(spec, options.output);
  fs::create_directories(cache);
  std::mutex log_mutex;
  const bool tty = log == &std::cerr && isatty(STDERR_FILENO);
  auto message = [&](const std::string& text) {
    if (!log) return;
    std::lock_guard<std::mutex> lock(log_mutex);
    if (tty) *log << "\r\033[K";
    *log << text << "\n" << std::flush;
  };
  auto info = [&](const std::string& text) {
    if (!options.quiet) message(text);
  };
  TaskPlan plan;

  // 1. Sequences: inputs that are missing are skipped now; the others are read from the cache or
  //    rendered first (one render task each).
  result.sequences.resize(spec.sequences.size());
  std::vector<int> render_of(spec.sequences.size(), -1);  // sequence → render task
  std::vector<int> sequence_of_render;                    // render task → sequence
  std::vector<char> expected(spec.sequences.size(), 0);   // available now or after its render
  std::vector<Clock::time_point> render_start;
  info("eval: preparing " + std::to_string(spec.sequences.size()) + " sequences in " + cache);
  for (size_t i = 0; i < spec.sequences.size(); ++i) {
    const EvalSequence& s = spec.sequences[i];
    PreparedSequence& p = result.sequences[i];
    p.spec = s;
    p.skip_reason = MissingSequenceInput(s);
    if (!p.skip_reason.empty()) {
      message("eval: skipping sequence '" + s.name + "': " + p.skip_reason);
      continue;
    }
    p.dir = SequenceDir(s, cache);
    if (SequenceReady(s, cache)) {
      ReadPreparedSequence(&p);
      if (!p.available) {
        message("eval: skipping sequence '" + s.name + "': " + p.skip_reason);
        continue;
      }
      info("eval: sequence '" + s.name + "' ready (" + std::to_string(p.frames) +
           " frames, cached)");
    } else {
      EvalTask t;
      t.args = {
          options.trailscope_exe, "eval", spec.file, "--render-sequence", s.name, "--cache", cache};
      t.log = (fs::path(options.output) / "logs" / ("render_" + s.name + ".txt")).string();
      t.label = "render " + s.name;
      render_of[i] = static_cast<int>(plan.renders.size());
      sequence_of_render.push_back(static_cast<int>(i));
      plan.renders.push_back(t);
    }
    expected[i] = 1;
  }

  // 2. Every (sequence, config, seed) of the sequences expected; with --resume the complete ones
  //    are kept (a sequence still to be rendered has none). A sequence runs its `configs:` (all
  //    when empty) and every baseline where there is trail ground truth to score it against
  //    (rendered and photo sequences always have it; a folder when it holds trail_mask/).
  auto configs_of = [&](size_t i) {
    const EvalSequence& s = spec.sequences[i];
    const bool has_trail =
        s.kind != EvalSequence::Kind::kFolder || result.sequences[i].has_trail_gt;
    std::vector<int> out;
    for (size_t c = 0; c < spec.configs.size(); ++c) {
      const bool listed = s.configs.empty() || std::find(s.configs.begin(), s.configs.end(),
                                                         spec.configs[c].name) != s.configs.end();
      if (spec.configs[c].baseline ? has_trail : listed) out.push_back(static_cast<int>(c));
    }
    return out;
  };
  auto keep_if_complete = [&](RunResult& r) {
    const PreparedSequence& seq = result.sequences[r.sequence];
    if (!options.resume || render_of[r.sequence] >= 0) return false;
    r.kept = WhyRunIncomplete(r.dir, seq.frames).empty();
    return r.kept;
  };
  std::vector<int> run_of_task, speed_of_task;  // plan index → result index
  for (size_t s = 0; s < spec.sequences.size(); ++s) {
    if (!expected[s]) continue;
    for (int c : configs_of(s))
      for (int seed : spec.seeds) {
        RunResult r;
        r.sequence = static_cast<int>(s);
        r.config = c;
        r.seed = seed;
        r.dir = (fs::path(options.output) / "runs" / spec.sequences[s].name / spec.configs[c].name /
                 ("seed_" + std::to_string(seed)))
                    .string();
        if (!keep_if_complete(r)) {
          EvalTask t;
          t.args = RunArguments(options.trailscope_exe, spec, spec.configs[c],
                                result.sequences[s].dir, r.dir, seed, /*save_masks=*/true);
          t.log = (fs::path(r.dir) / "log.txt").string();
          t.fresh_dir = r.dir;
          t.after = render_of[s];
          t.label =
              spec.sequences[s].name + "/" + spec.configs[c].name + "/seed " + std::to_string(seed);
          run_of_task.push_back(static_cast<int>(result.runs.size()));
          plan.runs.push_back(t);
        }
        result.runs.push_back(r);
      }
  }

  // 2b. Closed-loop flights: every (flight, config, seed), baselines included (a config without a
  //     detector flies straight ahead); they need no sequence.
  std::vector<int> flight_of_task(run_of_task.size(), -1);  // plan.runs index → flight result
  for (size_t f = 0; f < spec.flights.size(); ++f) {
    const EvalFlight& fl = spec.flights[f];
    for (size_t c = 0; c < spec.configs.size(); ++c) {
      if (!fl.configs.empty() &&
          std::find(fl.configs.begin(), fl.configs.end(), spec.configs[c].name) == fl.configs.end())
        continue;
      for (int seed : spec.seeds) {
        FlightResult r;
        r.flight = static_cast<int>(f);
        r.config = static_cast<int>(c);
        r.seed = seed;
        r.dir = (fs::path(options.output) / "flights" / fl.name / spec.configs[c].name /
                 ("seed_" + std::to_string(seed)))
                    .string();
        if (options.resume && fs::exists(fs::path(r.dir) / "flight.json") && ReadFlight(&r)) {
          r.kept = r.finished = true;
        } else {
          r.ok = r.kept = false;  // a flight.json that cannot be read is flown again
          r.error.clear();
          EvalTask t;
          t.args = FlyArguments(options.trailscope_exe, spec, spec.configs[c], fl, r.dir, seed);
          t.log = (fs::path(r.dir) / "log.txt").string();
          t.fresh_dir = r.dir;
          t.label = "fly " + fl.name + "/" + spec.configs[c].name + "/seed " + std::to_string(seed);
          run_of_task.push_back(-1);
          flight_of_task.push_back(static_cast<int>(result.flights.size()));
          plan.runs.push_back(t);
        }
        result.flights.push_back(r);
      }
    }
  }

  // 3. The serial speed pass: one run per config on the first sequence it runs on, nothing else
  //    running, no masks written (writing PNGs is not the pipeline's time). Baselines are
  //    references for trail success only: no speed pass.
  if (options.speed_pass) {
    for (size_t c = 0; c < spec.configs.size(); ++c) {
      if (spec.configs[c].baseline) continue;
      for (size_t s = 0; s < spec.sequences.size(); ++s) {
        const auto cs = configs_of(s);
        if (!expected[s] || std::find(cs.begin(), cs.end(), static_cast<int>(c)) == cs.end())
          continue;
        RunResult r;
        r.sequence = static_cast<int>(s);
        r.config = static_cast<int>(c);
        r.seed = spec.seeds.front();
        r.dir = (fs::path(options.output) / "speed" / spec.configs[c].name).string();
        if (!keep_if_complete(r)) {
          EvalTask t;
          t.args = RunArguments(options.trailscope_exe, spec, spec.configs[c],
                                result.sequences[s].dir, r.dir, r.seed, /*save_masks=*/false);
          t.log = (fs::path(r.dir) / "log.txt").string();
          t.fresh_dir = r.dir;
          t.after = render_of[s];
          t.label = "speed " + spec.configs[c].name + " on " + spec.sequences[s].name;
          speed_of_task.push_back(static_cast<int>(result.speed.size()));
          plan.serial.push_back(t);
        }
        result.speed.push_back(r);
        break;
      }
    }
  }

  // Scores a run from its outputs; a failed one keeps the executor's reason.
  auto score = [&](RunResult& r, bool save_masks) {
    try {
      r.metrics = EvaluateRun(r.dir, result.sequences[r.sequence], spec, save_masks);
      r.ok = true;
      if (save_masks) PruneScoredKeyframes(r.dir);
    } catch (const std::exception& e) {
      r.ok = false;
      r.error = std::string("evaluating the outputs failed: ") + e.what();
    }
  };

  // The kept runs are scored now, in parallel.
  std::vector<std::pair<RunResult*, bool>> kept;  // the run, whether it saved masks
  for (auto& r : result.runs)
    if (r.kept) kept.push_back({&r, true});
  for (auto& r : result.speed)
    if (r.kept) kept.push_back({&r, false});
  if (options.resume)
    info("eval: resume: " + std::to_string(kept.size()) + " of " +
         std::to_string(result.runs.size() + result.speed.size()) +
         " runs are complete and kept, " + std::to_string(plan.runs.size() + plan.serial.size()) +
         " to run");
  ParallelFor(static_cast<int>(kept.size()), options.jobs, [&](int i) {
    RunResult& r = *kept[i].first;
    score(r, kept[i].second);
    r.finished = true;
    try {
      r.wall_s = records::ReadSummaryJson((fs::path(r.dir) / "summary.json").string()).wall_s;
    } catch (const std::exception&) {
    }
  });

  // 4. The executor runs the plan; each run is scored as soon as it has ended.
  class Listener : public TaskListener {
   public:
    std::function<void(TaskGroup, int, const TaskOutcome&)> done;
    std::function<void(const TaskCounts&)> progress;
    std::function<void(const std::string&, bool)> say;
    void OnTaskDone(TaskGroup g, int i, const TaskOutcome& o) override { done(g, i, o); }
    void OnProgress(const TaskCounts& c) override { progress(c); }
    void OnMessage(const std::string& text, bool warning) override { say(text, warning); }
  } listener;
  listener.done = [&](TaskGroup group, int index, const TaskOutcome& o) {
    if (group == TaskGroup::kRender) {
      PreparedSequence& p = result.sequences[sequence_of_render[index]];
      if (o.ok)
        ReadPreparedSequence(&p);
      else
        p.skip_reason = o.error;
      if (!p.available)
        message("eval: skipping sequence '" + p.spec.name + "': " + p.skip_reason);
      else
        info("eval: sequence '" + p.spec.name + "' ready (" + std::to_string(p.frames) +
             " frames, " + std::to_string(static_cast<int>(o.wall_s)) + " s)");
      return;
    }
    const bool is_run = group == TaskGroup::kRun;
    if (is_run && flight_of_task[index] >= 0) {
      FlightResult& f = result.flights[flight_of_task[index]];
      f.finished = o.ran && (o.ok || !StopRequested());
      f.wall_s = o.wall_s;
      if (!o.ok)
        f.error = o.error;
      else
        ReadFlight(&f);
      if (!f.ok)
        message("eval: flight " + spec.flights[f.flight].name + "/" + spec.configs[f.config].name +
                "/seed " + std::to_string(f.seed) + " failed: " + f.error);
      return;
    }
    RunResult& r = is_run ? result.runs[run_of_task[index]] : result.speed[speed_of_task[index]];
    r.finished = o.ran && (o.ok || !StopRequested());  // one a stop ended did not finish
    r.wall_s = o.wall_s;
    if (!result.sequences[r.sequence].available) {
      r.error =
          "not run: sequence '" + result.sequences[r.sequence].spec.name + "' could not be made";
    } else if (!o.ok) {
      r.error = o.error;
    } else {
      score(r, is_run);
    }
    if (r.ok || !result.sequences[r.sequence].available) return;
    if (is_run)
      message("eval: run " + result.sequences[r.sequence].spec.name + "/" +
              spec.configs[r.config].name + "/seed " + std::to_string(r.seed) +
              " failed: " + r.error);
    else
      message("eval: speed run " + spec.configs[r.config].name + " failed: " + r.error);
  };
  listener.progress = [&](const TaskCounts& c) {
    if (!log || options.quiet) return;
    const std::string line = FormatProgress(c, Seconds(start));
    std::lock_guard<std::mutex> lock(log_mutex);
    if (tty)
      *log << "\r\033[K" << line << std::flush;
    else
      *log << line << "\n" << std::flush;
  };
  listener.say = [&](const std::string& text, bool warning) {
    if (warning)
      message(text);
    else
      info(text);
  };
  if (!plan.renders.empty() || !plan.runs.empty() || !plan.serial.empty()) {
    const bool finished = executor->Execute(plan, &listener);
    result.stopped = !finished;
  }
  if (tty && log && !options.quiet) *log << "\r\033[K" << std::flush;

  // Runs of sequences that could not be made are not part of the evaluation (after a stop every
  // planned run stays, to say what finished).
  auto drop_unavailable = [&](std::vector<RunResult>& runs) {
    runs.erase(
        std::remove_if(runs.begin(), runs.end(),
                       [&](const RunResult& r) { return !result.sequences[r.sequence].available; }),
        runs.end());
  };
  if (!result.stopped) {
    drop_unavailable(result.runs);
    drop_unavailable(result.speed);
  }
  result.wall_s = Seconds(start);
  return result;
}

}  // namespace trailscope::eval
