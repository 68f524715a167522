// What `--executor slurm` hands Slurm: the batch scripts (run here with bash, as Slurm would run
// them), the sbatch command lines, and the squeue / sacct output it reads back.
#include "trailscope/eval/slurm_batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "subprocess.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SlurmScriptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest -j runs this fixture's tests at once, and a shared folder was
    // removed under a running one (SerialJobRunsEveryTaskAndFailsWhenOneDid failed so once).
    dir_ = fs::path(TRAILSCOPE_BINARY_DIR) / "test_tmp" /
           ("slurm_script_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "status");
  }
  // Runs `script` as array task `task` (-1: not an array task) the way slurmstepd would.
  CapturedOutput RunScript(const std::string& text, int task) {
    const fs::path script = dir_ / "job.sh";
    std::ofstream(script) << text;
    std::vector<std::string> args = {"/usr/bin/env"};
    if (task >= 0) args.push_back("SLURM_ARRAY_TASK_ID=" + std::to_string(task));
    args.insert(args.end(), {"bash", script.string()});
    return Capture(args);
  }
  EvalTask Shell(const std::string& command, const std::string& name, bool fresh) {
    EvalTask t;
    t.args = {"/bin/sh", "-c", command};
    t.log = (dir_ / name / "log.txt").string();
    if (fresh) t.fresh_dir = (dir_ / name).string();
    t.label = name;
    return t;
  }
  fs::path dir_;
};

TEST(ShellQuote, SurvivesBashUnchanged) {
  for (const std::string s : {"plain", "it's", "two words", "$HOME `x` \"q\" \\ ;|&", "", "''"}) {
    const CapturedOutput r = Capture({"/bin/bash", "-c", "printf %s " + ShellQuote(s)});
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.out, s);
  }
}

// The log header is a command line a shell runs as the same argv.
TEST(LogHeader, IsAShellCommandLineOfTheSameWords) {
  const std::vector<std::string> args = {
      "/usr/bin/printf",        "[%s]", "plain",        "it's", "two words",
      "$HOME `x` \"q\" \\ ;|&", "",     "--set=a.b=1,2"};
  const std::string header = LogHeader(args);
  EXPECT_EQ(header.rfind("$ /usr/bin/printf '[%s]' plain 'it'\\''s' 'two words' ", 0), 0u)
      << header;
  EXPECT_EQ(header.back(), '\n');
  const CapturedOutput r = Capture({"/bin/bash", "-c", header.substr(2)});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, "[plain][it's][two words][$HOME `x` \"q\" \\ ;|&][][--set=a.b=1,2]");
}

TEST_F(SlurmScriptTest, ArrayTaskRunsItsCommandAndLeavesItsStatus) {
  fs::create_directories(dir_ / "run0");
  std::ofstream(dir_ / "run0" / "stale.txt") << "from an earlier run\n";
  const std::vector<EvalTask> tasks = {Shell("echo hello; echo to-stderr >&2", "run0", true),
                                       Shell("echo it broke >&2; exit 3", "run1", false)};
  const std::string script =
      ArrayScript(tasks, "runs", (dir_ / "status").string(), "two tasks\nfor the test");
  EXPECT_EQ(script.rfind("#!/bin/bash\n# two tasks\n# for the test\n", 0), 0u) << script;

  CapturedOutput r = RunScript(script, 0);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "run0" / "stale.txt"));  // fresh_dir re-created
  // The command heads the log (quoted only where a shell needs it), then its output.
  EXPECT_EQ(ReadText(dir_ / "run0" / "log.txt"),
            "$ /bin/sh -c 'echo hello; echo to-stderr >&2'\nhello\nto-stderr\n");
  std::istringstream status(ReadText(dir_ / "status" / "runs_0"));
  int exit_status = -1;
  double start = 0, end = 0;
  ASSERT_TRUE(status >> exit_status >> start >> end);
  EXPECT_EQ(exit_status, 0);
  EXPECT_GE(end, start);
  EXPECT_GT(start, 1.5e9);  // epoch seconds

  r = RunScript(script, 1);
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(ReadText(dir_ / "run1" / "log.txt"),
            "$ /bin/sh -c 'echo it broke >&2; exit 3'\nit broke\n");
  EXPECT_EQ(ReadText(dir_ / "status" / "runs_1").substr(0, 2), "3 ");

  r = RunScript(script, 7);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no task 7 in this array"), std::string::npos) << r.err;
  r = RunScript(script, -1);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("not a job array task"), std::string::npos) << r.err;
}

TEST_F(SlurmScriptTest, SerialJobRunsEveryTaskAndFailsWhenOneDid) {
  const std::vector<EvalTask> tasks = {Shell("exit 5", "speed_a", true),
                                       Shell("echo fine", "speed_b", true)};
  const CapturedOutput r =
      RunScript(SerialScript(tasks, "speed", (dir_ / "status").string(), "speed"), -1);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(ReadText(dir_ / "status" / "speed_0").substr(0, 2), "5 ");
  EXPECT_EQ(ReadText(dir_ / "status" / "speed_1").substr(0, 2), "0 ");
  EXPECT_EQ(ReadText(dir_ / "speed_b" / "log.txt"), "$ /bin/sh -c 'echo fine'\nfine\n");
}

TEST_F(SlurmScriptTest, CheckJobWritesItsMarkersAndNamesWhatCannotRun) {
  fs::create_directories(dir_ / "out");
  fs::create_directories(dir_ / "cache");
  const std::string report = (dir_ / "report.txt").string();
  CapturedOutput r = RunScript(CheckScript({(dir_ / "out").string(), (dir_ / "cache").string()},
                                           ".visible_x", {"/bin/sh"}, report),
                               -1);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / ".visible_x"));
  EXPECT_TRUE(fs::exists(dir_ / "cache" / ".visible_x"));
  EXPECT_FALSE(ReadText(report).empty());  // the node's name

  r = RunScript(CheckScript({(dir_ / "out").string()}, ".visible_y",
                            {"/bin/sh", (dir_ / "no_such_binary").string()}, report),
                -1);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not executable on"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no_such_binary"), std::string::npos) << r.err;

  r = RunScript(CheckScript({(dir_ / "absent" / "dir").string()}, ".visible_z", {}, report), -1);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("cannot write into"), std::string::npos) << r.err;
}

TEST(SbatchArgs, CarriesEveryOption) {
  SlurmOptions o;
  o.partition = "batch";
  o.account = "lab";
  o.time = "30";
  o.cpus_per_task = 2;
  o.mem = "4G";
  o.max_running = 8;
  SbatchJob runs;
  runs.name = "ts-runs";
  runs.script = "/o/runs.sh";
  runs.out = "/o/runs_%a.out";
  runs.err = "/o/runs_%a.err";
  runs.chdir = "/o";
  runs.array = "0-189";
  runs.dependency = "afterok:11,afterany:12";
  runs.tag = EvalJobTag("/o");
  EXPECT_EQ(
      SbatchArgs(o, runs),
      (std::vector<std::string>{
          "sbatch", "--parsable", "--job-name=ts-runs", "--output=/o/runs_%a.out",
          "--error=/o/runs_%a.err", "--chdir=/o", "--comment=trailscope-eval:/o", "--array=0-189%8",
          "--dependency=afterok:11,afterany:12", "--kill-on-invalid-dep=yes", "--partition=batch",
          "--account=lab", "--time=30", "--cpus-per-task=2", "--mem=4G", "/o/runs.sh"}));
  SbatchJob speed = runs;
  speed.tag = "";
  speed.array = "";
  speed.exclusive = true;
  speed.per_task_resources = false;
  speed.time_multiple = 4;  // four runs in turn: 4 × 30 minutes
  EXPECT_EQ(SbatchArgs(o, speed),
            (std::vector<std::string>{
                "sbatch", "--parsable", "--job-name=ts-runs", "--output=/o/runs_%a.out",
                "--error=/o/runs_%a.err", "--chdir=/o", "--dependency=afterok:11,afterany:12",
                "--kill-on-invalid-dep=yes", "--exclusive", "--nodes=1", "--partition=batch",
                "--account=lab", "--time=0-02:00:00", "--mem=4G", "/o/runs.sh"}));
  SbatchJob bare;
  bare.name = "c";
  bare.script = "s";
  bare.out = "o";
  bare.err = "e";
  bare.chdir = "d";
  EXPECT_EQ(SbatchArgs(SlurmOptions{}, bare),
            (std::vector<std::string>{"sbatch", "--parsable", "--job-name=c", "--output=o",
                                      "--error=e", "--chdir=d", "s"}));
}

TEST(SlurmText, JobIdsAndTimes) {
  EXPECT_EQ(ParseSbatchJobId("123\n"), 123);
  EXPECT_EQ(ParseSbatchJobId("4567;cluster2\n"), 4567);
  EXPECT_EQ(ParseSbatchJobId("Submitted batch job 5\n"), -1);
  EXPECT_EQ(ParseSbatchJobId(""), -1);
  EXPECT_EQ(FormatSlurmTime(93784), "1-02:03:04");
  EXPECT_EQ(FormatSlurmTime(300), "0-00:05:00");
}

TEST(SlurmText, ReadsSqueue) {
  const auto e = ParseSqueue(
      "10|N/A|COMPLETED|vm|None\n"
      "11|0|RUNNING|node7|None\n"
      "11|2|PENDING||JobArrayTaskLimit\n"
      "garbage line\n"
      "12|x|PENDING||None\n");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].job, 10);
  EXPECT_EQ(e[0].task, -1);
  EXPECT_EQ(e[0].state, "COMPLETED");
  EXPECT_EQ(e[0].node, "vm");
  EXPECT_EQ(e[1].job, 11);
  EXPECT_EQ(e[1].task, 0);
  EXPECT_EQ(e[1].node, "node7");
  EXPECT_EQ(e[2].task, 2);
  EXPECT_EQ(e[2].state, "PENDING");
  EXPECT_EQ(e[2].reason, "JobArrayTaskLimit");
}

TEST(SlurmText, ReadsSacct) {
  const auto e = ParseSacct(
      "12|COMPLETED|vm\n"
      "12.batch|COMPLETED|vm\n"
      "13_4|CANCELLED by 0|n2\n"
      "13_[5-9]|PENDING|None assigned\n"
      "14_0|OUT_OF_MEMORY|n3\n");
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].job, 12);
  EXPECT_EQ(e[0].task, -1);
  EXPECT_EQ(e[1].job, 13);
  EXPECT_EQ(e[1].task, 4);
  EXPECT_EQ(e[1].state, "CANCELLED");
  EXPECT_EQ(e[1].node, "n2");
  EXPECT_EQ(e[2].state, "OUT_OF_MEMORY");
}

TEST(SlurmText, FinalAndActiveStates) {
  for (const char* s : {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL",
                        "BOOT_FAIL", "DEADLINE", "PREEMPTED"}) {
    EXPECT_TRUE(IsFinalState(s)) << s;
    EXPECT_FALSE(IsActiveState(s)) << s;
  }
  for (const char* s : {"RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED"}) {
    EXPECT_TRUE(IsActiveState(s)) << s;
    EXPECT_FALSE(IsFinalState(s)) << s;
  }
  EXPECT_FALSE(IsFinalState("PENDING"));
  EXPECT_FALSE(IsActiveState("PENDING"));
}

}  // namespace
}  // namespace trailscope::eval
