// The local process pool (local_executor.h).
#include "trailscope/eval/local_executor.h"

#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "subprocess.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// The subprocesses running now, so a stop request can end them.
class RunningSet {
 public:
  void Add(pid_t pid) {
    std::lock_guard<std::mutex> lock(mutex_);
    pids_.insert(pid);
    if (stopping_) kill(pid, SIGTERM);
  }
  void Remove(pid_t pid) {
    std::lock_guard<std::mutex> lock(mutex_);
    pids_.erase(pid);
  }
  void TerminateAll() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    for (pid_t p : pids_) kill(p, SIGTERM);
  }

 private:
  std::mutex mutex_;
  std::set<pid_t> pids_;
  bool stopping_ = false;
};

TaskOutcome RunTask(const EvalTask& task, RunningSet* running) {
  TaskOutcome o;
  const auto t0 = Clock::now();
  std::error_code ec;
  if (!task.fresh_dir.empty()) {
    fs::remove_all(task.fresh_dir, ec);
    fs::create_directories(task.fresh_dir, ec);
  }
  if (!task.log.empty()) {
    fs::create_directories(fs::path(task.log).parent_path(), ec);
    std::ofstream(task.log) << LogHeader(task.args);  // the command heads its output
  }
  pid_t pid = 0;
  const int status =
      RunLogged(task.args, task.log, /*append=*/true, &o.state, &o.error, [&](pid_t p) {
        pid = p;
        running->Add(p);
      });
  if (pid != 0) running->Remove(pid);
  o.ran = pid != 0;
  o.wall_s = Seconds(t0);
  o.ok = status == 0;
  if (!o.ok) o.error += ": " + LastLines(task.log, 2);
  return o;
}

}  // namespace

bool LocalExecutor::Execute(const TaskPlan& plan, TaskListener* listener) {
  RunningSet running;
  std::atomic<bool> group_done{false};
  // Ends the running subprocesses once a stop is requested (the workers then start no more).
  auto watch = [&] {
    while (!group_done.load()) {
      if (StopRequested()) {
        running.TerminateAll();
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  };
  std::vector<char> render_ok(plan.renders.size(), 0);
  std::mutex counts_mutex;
  TaskCounts counts;
  counts.total = static_cast<int>(plan.runs.size());
  counts.pending = counts.total;

  auto run_group = [&](const std::vector<EvalTask>& tasks, TaskGroup group, int jobs) {
    group_done = false;
    std::thread watcher(watch);
    std::atomic<int> next{0};
    std::vector<std::thread> workers;
    const int count = std::max(1, std::min(jobs, static_cast<int>(tasks.size())));
    for (int w = 0; w < count; ++w)
      workers.emplace_back([&] {
        for (int i = next++; i < static_cast<int>(tasks.size()); i = next++) {
          const EvalTask& t = tasks[i];
          TaskOutcome o;
          if (StopRequested()) {
            o.state = "not started";
            o.error = "not run: the evaluation was stopped";
          } else if (t.after >= 0 && !render_ok[t.after]) {
            o.state = "not started";
            o.error = "not run: its sequence could not be made";
          } else {
            if (group == TaskGroup::kRun) {
              std::lock_guard<std::mutex> lock(counts_mutex);
              --counts.pending;
              ++counts.running;
            }
            o = RunTask(t, &running);
          }
          if (group == TaskGroup::kRender) render_ok[i] = o.ok ? 1 : 0;
          listener->OnTaskDone(group, i, o);
          if (group == TaskGroup::kRun) {
            TaskCounts now;
            {
              std::lock_guard<std::mutex> lock(counts_mutex);
              if (o.ran)
                --counts.running;
              else
                --counts.pending;
              ++counts.done;
              counts.failed += o.ok ? 0 : 1;
              now = counts;
            }
            listener->OnProgress(now);
          }
        }
      });
    for (auto& t : workers) t.join();
    group_done = true;
    watcher.join();
  };
  run_group(plan.renders, TaskGroup::kRender, jobs_);
  run_group(plan.runs, TaskGroup::kRun, jobs_);
  run_group(plan.serial, TaskGroup::kSerial, 1);
  return !StopRequested();
}

}  // namespace trailscope::eval
