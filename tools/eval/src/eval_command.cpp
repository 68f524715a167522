// The `trailscope eval` command (eval_command.h).
#include "trailscope/eval/eval_command.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "trailscope/eval/eval_file.h"
#include "trailscope/eval/evaluation_runner.h"
#include "trailscope/eval/local_executor.h"
#include "trailscope/eval/report.h"
#include "trailscope/eval/sequence_cache.h"
#include "trailscope/eval/slurm_batch.h"
#include "trailscope/eval/slurm_executor.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2, kExitStopped = 130;

const char* kEvalHelp =
    R"(usage: trailscope eval EVAL.yaml [--output D] [--executor local|slurm] [--jobs N] [--resume]
                       [--quiet] [--no-speed] [--dry-run] [--slurm-* ...]

Runs every (sequence, config, seed) of the evaluation file with `trailscope run --save-masks`, then one run
per config serially for the speed table, and writes into D: report.md (Table 2 and one table per metric
family), <table>.csv, report.json, plots/*.png, runs/<sequence>/<config>/seed_<n>/ and speed/<config>/.
Rendered trailsim sequences are cached (the eval file's cache:, default D/sequences).

options:
  --output D         report folder (default: out/eval/<eval file name>)
  --executor E       local (default): --jobs subprocesses on this machine; slurm: Slurm job arrays
                     (renders, then runs; the speed pass as one job with a node to itself)
  --jobs N           parallel runs of the local executor (default 2)
  --resume           keep the runs already complete in D (summary.json ok, every frame in
                     frames.jsonl) and run only the missing or incomplete ones
  --quiet            no progress, warnings and errors only
  --no-speed         skip the serial speed pass
  --dry-run          check the eval file and list the sequences, configs and number of runs; run nothing
  --trailscope EXE   the trailscope binary the renders and runs use (default: this one)
  -h, --help         this help

Slurm (also keys of the eval file's slurm: map: partition, account, time, cpus_per_task, mem,
max_running; the command line wins):
  --slurm-partition P      sbatch --partition
  --slurm-account A        sbatch --account
  --slurm-time T           sbatch --time per task (the speed job gets T times its number of runs)
  --slurm-cpus-per-task N  sbatch --cpus-per-task
  --slurm-mem M            sbatch --mem per task (e.g. 4G)
  --slurm-max-running N    at most N tasks of an array at once (--array=...%N)
  --slurm-poll S           seconds between squeue calls (default 5; command line only)
D and the cache must be on a filesystem the nodes share (a first tiny job checks). Ctrl-C cancels the
jobs (scancel); --resume then runs what did not finish.

internal: --render-sequence NAME [--cache C] renders one sequence of the eval file into the cache (the
render tasks of both executors run this).

exit status: 0 when every run succeeded, 1 when a run failed (the report is still written), 2 for bad
usage or an invalid eval file (every problem listed as file:line:column), 130 when stopped by Ctrl-C.
)";

std::string SelfExe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : p.string();
}

bool ParseInt(const std::string& v, int lo, int hi, int* out) {
  try {
    size_t used = 0;
    const int x = std::stoi(v, &used);
    if (used != v.size() || x < lo || x > hi) return false;
    *out = x;
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

extern "C" void OnInterrupt(int) { RequestStop(); }

// SIGINT, SIGTERM and SIGHUP (the terminal went away) ask the executors to stop (and cancel their
// jobs) instead of killing this process.
class StopOnSignals {
 public:
  StopOnSignals() {
    ClearStopRequest();
    struct sigaction sa = {};
    sa.sa_handler = OnInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
    // Under nohup SIGHUP is ignored on purpose: keep it so.
    sigaction(SIGHUP, nullptr, &old_hup_);
    if (old_hup_.sa_handler != SIG_IGN) sigaction(SIGHUP, &sa, nullptr);
  }
  ~StopOnSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    sigaction(SIGHUP, &old_hup_, nullptr);
  }

 private:
  struct sigaction old_int_ = {}, old_term_ = {}, old_hup_ = {};
};

std::string Timestamp() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", std::localtime(&t));
  return std::string(buf) + "-" + std::to_string(getpid());
}

// What finished, for the message after a stop.
std::string FinishedSummary(const EvaluationResult& r) {
  int finished = 0, ok = 0, speed_finished = 0;
  for (const auto& run : r.runs) {
    finished += run.finished ? 1 : 0;
    ok += run.finished && run.ok ? 1 : 0;
  }
  for (const auto& run : r.speed) speed_finished += run.finished && run.ok ? 1 : 0;
  return std::to_string(finished) + " of " + std::to_string(r.runs.size()) + " runs finished (" +
         std::to_string(ok) + " ok, " + std::to_string(finished - ok) + " failed), " +
         std::to_string(speed_finished) + " of " + std::to_string(r.speed.size()) + " speed runs";
}

}  // namespace

int RunEvalCommand(int argc, char** argv) {
  std::string file, output, exe, executor = "local", render_sequence, cache;
  int jobs = 2;
  double poll_s = 5;
  bool quiet = false, speed = true, dry_run = false, resume = false;
  SlurmOptions slurm_cli;
  std::vector<std::string> slurm_problems;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) {
        std::cerr << "trailscope eval: " << a << " needs a value\n" << kEvalHelp;
        return false;
      }
      *out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "-h" || a == "--help") {
      std::cout << kEvalHelp;
      return kExitOk;
    } else if (a == "--output") {
      if (!value(&output)) return kExitUsage;
    } else if (a == "--trailscope") {
      if (!value(&exe)) return kExitUsage;
    } else if (a == "--render-sequence") {
      if (!value(&render_sequence)) return kExitUsage;
    } else if (a == "--cache") {
      if (!value(&cache)) return kExitUsage;
    } else if (a == "--executor") {
      if (!value(&executor)) return kExitUsage;
      if (executor != "local" && executor != "slurm") {
        std::cerr << "trailscope eval: --executor must be local or slurm, got '" << executor
                  << "'\n";
        return kExitUsage;
      }
    } else if (a == "--jobs") {
      if (!value(&v)) return kExitUsage;
      if (!ParseInt(v, 1, 256, &jobs)) {
        std::cerr << "trailscope eval: --jobs must be an integer in [1, 256], got '" << v << "'\n";
        return kExitUsage;
      }
    } else if (a == "--slurm-partition" || a == "--slurm-account") {
      if (!value(&v)) return kExitUsage;
      const std::string problem = CheckSlurmName(v, a);
      if (!problem.empty()) slurm_problems.push_back(problem);
      (a == "--slurm-partition" ? slurm_cli.partition : slurm_cli.account) = v;
    } else if (a == "--slurm-time") {
      if (!value(&slurm_cli.time)) return kExitUsage;
      const std::string problem = CheckSlurmTime(slurm_cli.time, a);
      if (!problem.empty()) slurm_problems.push_back(problem);
    } else if (a == "--slurm-mem") {
      if (!value(&slurm_cli.mem)) return kExitUsage;
      const std::string problem = CheckSlurmMem(slurm_cli.mem, a);
      if (!problem.empty()) slurm_problems.push_back(problem);
    } else if (a == "--slurm-cpus-per-task" || a == "--slurm-max-running") {
      if (!value(&v)) return kExitUsage;
      int* target =
          a == "--slurm-cpus-per-task" ? &slurm_cli.cpus_per_task : &slurm_cli.max_running;
      const int hi = a == "--slurm-cpus-per-task" ? 4096 : 1000000;
      if (!ParseInt(v, 1, hi, target))
        slurm_problems.push_back(a + " must be an integer in [1, " + std::to_string(hi) +
                                 "], got '" + v + "'");
    } else if (a == "--slurm-poll") {
      if (!value(&v)) return kExitUsage;
      try {
        size_t used = 0;
        poll_s = std::stod(v, &used);
        if (used != v.size() || !(poll_s >= 0.1 && poll_s <= 3600)) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        slurm_problems.push_back("--slurm-poll must be seconds in [0.1, 3600], got '" + v + "'");
      }
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--dry-run") {
      dry_run = true;
    } else if (a == "--no-speed") {
      speed = false;
    } else if (a == "--resume") {
      resume = true;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "trailscope eval: unknown option '" << a << "'\n" << kEvalHelp;
      return kExitUsage;
    } else if (file.empty()) {
      file = a;
    } else {
      std::cerr << "trailscope eval: more than one eval file ('" << file << "', '" << a << "')\n";
      return kExitUsage;
    }
  }
  if (file.empty()) {
    std::cerr << "trailscope eval: missing EVAL.yaml\n" << kEvalHelp;
    return kExitUsage;
  }
  if (!slurm_problems.empty()) {
    for (const auto& p : slurm_problems) std::cerr << "trailscope eval: " << p << "\n";
    return kExitUsage;
  }
  EvalSpec spec;
  std::vector<std::string> errors;
  if (!LoadEvalFile(file, &spec, &errors)) {
    for (const auto& e : errors) std::cerr << e << "\n";
    return kExitUsage;
  }
  output = fs::absolute(output.empty() ? (fs::path("out/eval") / fs::path(file).stem()).string()
                                       : output)
               .lexically_normal()
               .string();

  // One render task (what both executors run for a sequence that is not in the cache yet).
  if (!render_sequence.empty()) {
    for (const auto& s : spec.sequences) {
      if (s.name != render_sequence) continue;
      const std::string dir = cache.empty() ? CacheFolder(spec, output)
                                            : fs::absolute(cache).lexically_normal().string();
      std::error_code ec;
      fs::create_directories(dir, ec);
      const std::string problem = RenderSequence(s, dir);
      if (!problem.empty()) {
        std::cerr << "trailscope eval: sequence '" << s.name << "': " << problem << "\n";
        return kExitFailure;
      }
      std::cout << "sequence '" << s.name << "' ready in " << SequenceDir(s, dir) << "\n";
      return kExitOk;
    }
    std::cerr << "trailscope eval: " << spec.file << " has no sequence '" << render_sequence
              << "'\n";
    return kExitUsage;
  }

  if (dry_run) {
    // Baselines run on every sequence (a folder only when it holds trail_mask/, known at run time).
    size_t contenders = 0, baselines = 0;
    for (const auto& c : spec.configs) (c.baseline ? baselines : contenders) += 1;
    size_t runs = 0;
    for (const auto& q : spec.sequences) {
      const size_t configs = (q.configs.empty() ? contenders : q.configs.size()) + baselines;
      runs += configs * spec.seeds.size();
      const bool present = MissingSequenceInput(q).empty();
      std::cout << "sequence " << q.name << ": " << configs << " configs"
                << (present ? "" : " (input absent: will be skipped)") << "\n";
    }
    size_t flights = 0;
    for (const auto& f : spec.flights) {
      const size_t configs = f.configs.empty() ? spec.configs.size() : f.configs.size();
      flights += configs * spec.seeds.size();
      std::cout << "flight " << f.name << ": " << configs << " configs\n";
    }
    for (const auto& c : spec.configs)
      std::cout << (c.baseline ? "baseline " : "config ") << c.name << ": " << c.path << "\n";
    if (!spec.flights.empty()) std::cout << flights << " flights\n";
    std::cout << runs << " runs (" << spec.seeds.size() << " seeds) + "
              << (spec.sequences.empty() ? 0 : contenders) << " speed runs\n";
    return kExitOk;
  }
  EvaluationOptions options;
  options.output = output;
  options.trailscope_exe = exe.empty() ? SelfExe() : fs::absolute(exe).string();
  options.jobs = jobs;
  options.quiet = quiet;
  options.speed_pass = speed;
  options.resume = resume;
  std::string error;
  if (!options.IsValid(&error)) {
    std::cerr << "trailscope eval: " << error << "\n";
    return kExitUsage;
  }
  std::unique_ptr<TaskExecutor> chosen;
  if (executor == "slurm") {
    const std::string missing = SlurmExecutor::MissingCommands();
    if (!missing.empty()) {
      std::cerr << "trailscope eval: " << missing << "\n";
      return kExitUsage;
    }
    SlurmExecutorConfig config;
    config.options = spec.slurm;
    config.options.MergeFrom(slurm_cli);  // the command line wins
    config.work_dir = (fs::path(output) / "slurm" / Timestamp()).string();
    config.shared_dirs = {output, CacheFolder(spec, output)};
    config.executables = {options.trailscope_exe};
    config.job_name = "trailscope-eval-" + fs::path(file).stem().string();
    config.tag = EvalJobTag(output);
    config.poll_s = poll_s;
    chosen = std::make_unique<SlurmExecutor>(config);
  } else {
    chosen = std::make_unique<LocalExecutor>(jobs);
  }
  try {
    fs::create_directories(options.output);
    StopOnSignals stop_on_signals;
    const EvaluationResult result = RunEvaluation(spec, options, chosen.get(), &std::cerr);
    if (result.stopped) {
      std::cerr << "eval: stopped: " << FinishedSummary(result)
                << "; no report written. Their outputs stay in " << options.output
                << "; run the same command with --resume to finish the rest.\n";
      return kExitStopped;
    }
    WriteReport(result, options.output);
    if (!quiet)
      std::cerr << "eval: " << result.runs.size() << " runs (" << result.failed_runs() << " failed"
                << (resume ? ", " + std::to_string(result.kept_runs()) + " kept" : "") << ") in "
                << static_cast<int>(result.wall_s) << " s; report in " << options.output
                << "/report.md\n";
    return result.failed_runs() > 0 ? kExitFailure : kExitOk;
  } catch (const SlurmSubmitError& e) {
    std::cerr << "trailscope eval: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "trailscope eval: " << e.what() << "\n";
    return kExitFailure;
  }
}

}  // namespace trailscope::eval
