// What `trailscope eval` hands an executor: command lines in three groups (sequence renders, the
// evaluated runs, the serial speed runs) and a listener that hears how each ended. An executor
// knows nothing of evaluations; evaluation_runner.h builds the plan and scores the runs' outputs.
// Two executors: LocalExecutor (a process pool on this machine, local_executor.h) and
// SlurmExecutor (job arrays on a cluster, slurm_executor.h).
#pragma once

#include <string>
#include <vector>

namespace trailscope::eval {

// One command: a render (`trailscope eval ... --render-sequence NAME`) or a `trailscope run`.
struct EvalTask {
  std::vector<std::string> args;  // argv; args[0] is an absolute path
  std::string log;                // the command's stdout and stderr (a run's log.txt)
  std::string fresh_dir;          // removed and re-created before the command ("" = none)
  int after = -1;                 // the render it needs (index into renders), -1 = none
  std::string label;              // for messages, e.g. "straight/oracle/seed 1"
};

// The first line of every task's log: "$ " and the command, each word quoted for a POSIX shell only
// when it needs it, so the line can be pasted to run the task again.
std::string LogHeader(const std::vector<std::string>& args);

struct TaskPlan {
  std::vector<EvalTask> renders;  // run in parallel
  std::vector<EvalTask> runs;     // in parallel; each once its render (`after`) has ended
  std::vector<EvalTask> serial;   // one at a time with nothing else on the machine (speed pass)
};

enum class TaskGroup { kRender, kRun, kSerial };

struct TaskOutcome {
  bool ran = false;   // false: never started (its render failed, or the evaluation was stopped)
  bool ok = false;    // ran and exited with status 0
  std::string state;  // local: "exit 0", "exit 1", "signal 9"; Slurm: the job state (COMPLETED,
                      // FAILED, TIMEOUT, OUT_OF_MEMORY, NODE_FAIL, CANCELLED, ...)
  std::string error;  // when not ok: why, with the last lines of the log (and of the task's
                      // stderr on Slurm)
  double wall_s = 0;  // the command's wall time
};

// The evaluated runs (TaskPlan::runs) by where they are, for the progress line.
struct TaskCounts {
  int total = 0, done = 0, failed = 0, running = 0, pending = 0;
};

class TaskListener {
 public:
  virtual ~TaskListener() = default;
  // Once per task, when it has ended (or will never run). May be called from several threads at
  // once for different tasks; a render's call comes before the calls of the tasks after it.
  virtual void OnTaskDone(TaskGroup group, int index, const TaskOutcome& outcome) = 0;
  virtual void OnProgress(const TaskCounts& runs) = 0;
  // Information (`warning` false: not shown with --quiet) or a warning.
  virtual void OnMessage(const std::string& text, bool warning) = 0;
};

class TaskExecutor {
 public:
  virtual ~TaskExecutor() = default;
  virtual std::string Name() const = 0;
  // Runs the plan and returns once every task has ended, or early when StopRequested() (then the
  // tasks still running are stopped or cancelled; it returns false). Throws std::runtime_error
  // when the executor itself cannot go on (a submission refused, the output not visible ...).
  virtual bool Execute(const TaskPlan& plan, TaskListener* listener) = 0;
};

// A stop request (Ctrl-C): set from a signal handler, read by the executors. Async-signal-safe.
void RequestStop();
bool StopRequested();
void ClearStopRequest();

// "eval: runs 3/8 done (1 failed), 2 running, 3 pending, 40 s elapsed, ETA 60 s".
std::string FormatProgress(const TaskCounts& runs, double elapsed_s);

}  // namespace trailscope::eval
