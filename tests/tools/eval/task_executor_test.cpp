// The executors on small shell commands: the local pool (renders before runs, a run whose render
// failed is not started, a stop ends the running commands), and the Slurm executor's own failures
// against stand-in sbatch / squeue / scancel scripts (a real cluster: evaluation_slurm_test.cpp).
#include "trailscope/eval/task_executor.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "trailscope/eval/eval_command.h"
#include "trailscope/eval/local_executor.h"
#include "trailscope/eval/slurm_executor.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Records every call.
class RecordingListener : public TaskListener {
 public:
  void OnTaskDone(TaskGroup g, int i, const TaskOutcome& o) override {
    std::lock_guard<std::mutex> lock(mutex_);
    order.push_back({g, i});
    outcomes[{g, i}] = o;
  }
  void OnProgress(const TaskCounts& c) override {
    std::lock_guard<std::mutex> lock(mutex_);
    last = c;
  }
  void OnMessage(const std::string& text, bool) override {
    std::lock_guard<std::mutex> lock(mutex_);
    messages += text + "\n";
  }
  std::vector<std::pair<TaskGroup, int>> order;
  std::map<std::pair<TaskGroup, int>, TaskOutcome> outcomes;
  TaskCounts last;
  std::string messages;

 private:
  std::mutex mutex_;
};

class ExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(TRAILSCOPE_BINARY_DIR) / "test_tmp" / "task_executor_test" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ClearStopRequest();
  }
  void TearDown() override { ClearStopRequest(); }
  EvalTask Shell(const std::string& command, const std::string& name, int after = -1) {
    EvalTask t;
    t.args = {"/bin/sh", "-c", command};
    t.log = (dir_ / name / "log.txt").string();
    t.fresh_dir = (dir_ / name).string();
    t.after = after;
    t.label = name;
    return t;
  }
  fs::path dir_;
};

TEST_F(ExecutorTest, LocalRunsRendersFirstAndSkipsRunsOfFailedRenders) {
  TaskPlan plan;
  const std::string seq = (dir_ / "seq_a").string();
  plan.renders = {Shell("echo made > " + seq, "render_a"),
                  Shell("echo no space left >&2; exit 1", "render_b")};
  plan.runs = {Shell("cat " + seq, "run_a", 0), Shell("echo never", "run_b", 1),
               Shell("echo broken >&2; exit 4", "run_c")};
  plan.serial = {Shell("echo timed", "speed_a", 0)};
  RecordingListener l;
  LocalExecutor executor(2);
  EXPECT_TRUE(executor.Execute(plan, &l));

  ASSERT_EQ(l.outcomes.size(), 6u);
  // Both renders are reported before any run.
  EXPECT_EQ(l.order[0].first, TaskGroup::kRender);
  EXPECT_EQ(l.order[1].first, TaskGroup::kRender);
  EXPECT_EQ(l.order.back().first, TaskGroup::kSerial);
  const auto& render_b = l.outcomes[{TaskGroup::kRender, 1}];
  EXPECT_FALSE(render_b.ok);
  EXPECT_EQ(render_b.state, "exit 1");
  EXPECT_NE(render_b.error.find("no space left"), std::string::npos) << render_b.error;
  const auto& run_a = l.outcomes[{TaskGroup::kRun, 0}];
  EXPECT_TRUE(run_a.ok) << run_a.error;
  // Ran after its render; the command heads its log, as with the Slurm executor.
  EXPECT_EQ(ReadText(dir_ / "run_a" / "log.txt"), "$ /bin/sh -c 'cat " + seq + "'\nmade\n");
  const auto& run_b = l.outcomes[{TaskGroup::kRun, 1}];
  EXPECT_FALSE(run_b.ran);
  EXPECT_NE(run_b.error.find("its sequence could not be made"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "run_b" / "log.txt"));
  const auto& run_c = l.outcomes[{TaskGroup::kRun, 2}];
  EXPECT_TRUE(run_c.ran);
  EXPECT_EQ(run_c.state, "exit 4");
  EXPECT_NE(run_c.error.find("exit status 4"), std::string::npos) << run_c.error;
  EXPECT_NE(run_c.error.find("broken"), std::string::npos) << run_c.error;
  EXPECT_TRUE((l.outcomes[{TaskGroup::kSerial, 0}].ok));
  EXPECT_EQ(l.last.total, 3);
  EXPECT_EQ(l.last.done, 3);
  EXPECT_EQ(l.last.failed, 2);
  EXPECT_EQ(l.last.running, 0);
  EXPECT_EQ(l.last.pending, 0);
}

TEST_F(ExecutorTest, LocalStopEndsTheRunningCommandsAndStartsNoMore) {
  TaskPlan plan;
  plan.runs = {Shell("echo started; exec sleep 60", "long")};
  plan.serial = {Shell("echo should not run", "after")};
  RecordingListener l;
  LocalExecutor executor(1);
  std::thread stopper([&] {
    for (int i = 0; i < 200 && !fs::exists(dir_ / "long" / "log.txt"); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    RequestStop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(executor.Execute(plan, &l));
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  const auto& run = l.outcomes[{TaskGroup::kRun, 0}];
  EXPECT_TRUE(run.ran);
  EXPECT_FALSE(run.ok);
  EXPECT_EQ(run.state, "signal 15");
  EXPECT_FALSE((l.outcomes[{TaskGroup::kSerial, 0}].ran));
  EXPECT_FALSE(fs::exists(dir_ / "after" / "log.txt"));
}

// PATH replaced by a folder of stand-in Slurm commands for one test (nothing else is on it: the
// stand-ins name the tools they use by their full paths).
class FakeSlurm {
 public:
  explicit FakeSlurm(const fs::path& dir) : dir_(dir), old_path_(std::getenv("PATH")) {
    fs::create_directories(dir_ / "bin");
    setenv("PATH", (dir_ / "bin").c_str(), 1);
  }
  ~FakeSlurm() { setenv("PATH", old_path_.c_str(), 1); }
  void Command(const std::string& name, const std::string& body) {
    const fs::path p = dir_ / "bin" / name;
    std::ofstream(p) << "#!/bin/sh\n" << body;
    fs::permissions(p, fs::perms::owner_all);
  }
  fs::path dir() const { return dir_; }

 private:
  fs::path dir_;
  std::string old_path_;
};

TEST_F(ExecutorTest, SlurmSaysWhenTheNodesDoNotSeeTheOutputFolder) {
  FakeSlurm slurm(dir_);
  // sbatch accepts every job and runs none; squeue says each finished on a node elsewhere (a
  // node that cannot see this folder: the check job's marker never appears here).
  const std::string log = (dir_ / "calls.log").string();
  slurm.Command("sbatch", "n=$(/bin/cat " + (dir_ / "next").string() +
                              " 2>/dev/null || echo 100)\n" + "echo $((n + 1)) > " +
                              (dir_ / "next").string() + "\necho \"sbatch $*\" >> " + log +
                              "\necho $n\n");
  slurm.Command(
      "squeue",
      "while [ $# -gt 0 ]; do [ \"$1\" = -j ] && ids=$2; shift; done\n"
      "for id in $(echo \"$ids\" | /usr/bin/tr , ' '); do echo \"$id|N/A|COMPLETED|n7|None\"; "
      "done\n");
  slurm.Command("scancel", "echo \"scancel $*\" >> " + log + "\n");
  SlurmExecutorConfig config;
  config.work_dir = (dir_ / "work").string();
  config.shared_dirs = {(dir_ / "out").string()};
  config.executables = {"/bin/sh"};
  config.poll_s = 0.1;
  config.file_grace_s = 0.3;
  TaskPlan plan;
  plan.runs = {Shell("true", "run_a")};
  RecordingListener l;
  SlurmExecutor executor(config);
  try {
    executor.Execute(plan, &l);
    FAIL() << "no error";
  } catch (const SlurmSubmitError& e) {
    FAIL() << "not a submit error: " << e.what();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(
        what.find("the folder " + (dir_ / "out").string() + " is not visible from the Slurm nodes"),
        std::string::npos)
        << what;
    EXPECT_NE(what.find("check job 100 ended COMPLETED on node n7"), std::string::npos) << what;
  }
  EXPECT_TRUE(l.outcomes.empty());  // no run is reported as run
  const std::string calls = ReadText(log);
  EXPECT_NE(calls.find("--dependency=afterok:100"), std::string::npos) << calls;  // runs after it
  EXPECT_NE(calls.find("scancel 100 101"), std::string::npos) << calls;  // everything cancelled
}

TEST_F(ExecutorTest, SlurmRefusingTheFirstJobIsASubmitError) {
  FakeSlurm slurm(dir_);
  slurm.Command("sbatch",
                "echo 'sbatch: error: invalid partition specified: nosuch' >&2\nexit 1\n");
  slurm.Command("squeue", "exit 0\n");
  slurm.Command("scancel", "exit 0\n");
  SlurmExecutorConfig config;
  config.work_dir = (dir_ / "work").string();
  config.shared_dirs = {dir_.string()};
  TaskPlan plan;
  plan.runs = {Shell("true", "run_a")};
  RecordingListener l;
  SlurmExecutor executor(config);
  try {
    executor.Execute(plan, &l);
    FAIL() << "no error";
  } catch (const SlurmSubmitError& e) {
    EXPECT_NE(std::string(e.what()).find("invalid partition specified: nosuch"), std::string::npos)
        << e.what();
  }
}

TEST_F(ExecutorTest, SlurmRefusesWhileJobsOfAnEarlierEvaluationIntoTheFolderAreQueued) {
  // The earlier evaluation's command died without cancelling (kill -9): its runs array is still
  // queued, tagged with the same output folder; another folder's job is not in the way.
  FakeSlurm slurm(dir_);
  const std::string log = (dir_ / "calls.log").string();
  const std::string tag = "trailscope-eval:" + (dir_ / "out").string();
  slurm.Command("sbatch", "echo \"sbatch $*\" >> " + log + "\necho 5\n");
  slurm.Command("squeue", "echo '40|trailscope-eval:/elsewhere'\necho '41|" + tag + "'\necho '42|" +
                              tag + "'\n");
  slurm.Command("scancel", "exit 0\n");
  SlurmExecutorConfig config;
  config.work_dir = (dir_ / "work").string();
  config.shared_dirs = {(dir_ / "out").string()};
  config.tag = tag;
  TaskPlan plan;
  plan.runs = {Shell("true", "run_a")};
  RecordingListener l;
  SlurmExecutor executor(config);
  try {
    executor.Execute(plan, &l);
    FAIL() << "no error";
  } catch (const SlurmSubmitError& e) {
    EXPECT_NE(std::string(e.what()).find("jobs of an earlier evaluation into this output folder "
                                         "are still in the queue (41 42)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(log));  // nothing submitted
}

TEST_F(ExecutorTest, EvalWithoutSbatchOnThePathExitsTwo) {
  FakeSlurm slurm(dir_);  // an empty PATH folder
  EXPECT_NE(SlurmExecutor::MissingCommands().find("sbatch, squeue, scancel are not there"),
            std::string::npos)
      << SlurmExecutor::MissingCommands();
  std::ofstream(dir_ / "graph.yaml") << "trailscope: 1\nnodes: []\n";
  std::ofstream(dir_ / "eval.yaml") << "trailscope_eval: 1\n"
                                       "sequences: [{ scenario: straight, frames: 10 }]\n"
                                       "configs: [{ name: a, path: graph.yaml }]\n";
  const std::string file = (dir_ / "eval.yaml").string(), out = (dir_ / "out").string();
  std::vector<std::string> args = {"eval", file, "--executor", "slurm", "--output", out, "--quiet"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  const int status = RunEvalCommand(static_cast<int>(argv.size()), argv.data());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.find("--executor slurm needs sbatch, squeue and scancel on the PATH"),
            std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "report.md"));
}

TEST_F(ExecutorTest, BadSlurmOptionsOnTheCommandLineExitTwo) {
  std::ofstream(dir_ / "graph.yaml") << "trailscope: 1\nnodes: []\n";
  std::ofstream(dir_ / "eval.yaml") << "trailscope_eval: 1\n"
                                       "sequences: [{ scenario: straight, frames: 10 }]\n"
                                       "configs: [{ name: a, path: graph.yaml }]\n";
  std::vector<std::string> args = {
      "eval", (dir_ / "eval.yaml").string(), "--executor", "slurm", "--slurm-time",
      "2h",   "--slurm-max-running",         "0"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  const int status = RunEvalCommand(static_cast<int>(argv.size()), argv.data());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 2);
  EXPECT_NE(err.find("--slurm-time '2h' is not a Slurm time"), std::string::npos) << err;
  EXPECT_NE(err.find("--slurm-max-running must be an integer in [1, 1000000], got '0'"),
            std::string::npos)
      << err;
}

TEST(ProgressLine, SaysWhereTheRunsAre) {
  TaskCounts c;
  c.total = 8;
  EXPECT_EQ(FormatProgress(c, 3),
            "eval: runs 0/8 done (0 failed), 0 running, 0 pending, 3 s elapsed");
  c.done = 2;
  c.failed = 1;
  c.running = 2;
  c.pending = 4;
  EXPECT_EQ(FormatProgress(c, 40),
            "eval: runs 2/8 done (1 failed), 2 running, 4 pending, 40 s elapsed, ETA 120 s");
}

}  // namespace
}  // namespace trailscope::eval
