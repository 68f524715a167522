// Batch scripts, sbatch command lines and squeue / sacct output (slurm_batch.h).
#include "trailscope/eval/slurm_batch.h"

#include <cctype>
#include <cstdio>
#include <sstream>

namespace trailscope::eval {
namespace {

// The shell function every script runs its tasks with: re-creates the fresh folder, runs the
// command with its output in the log, and leaves "<status> <start> <end>" in the status file (the
// driver reads the run's wall time and exit status from it; Slurm's state says how it ended).
std::string TaskFunction(const std::string& status_dir) {
  return "status_dir=" + ShellQuote(status_dir) +
         "\n"
         "run_task() {  # STATUS_NAME FRESH_DIR LOG LOG_HEADER COMMAND...\n"
         "  local name=$1 fresh=$2 log=$3 header=$4 start status\n"
         "  shift 4\n"
         "  start=$(date +%s.%N)\n"
         "  if [ -n \"$fresh\" ]; then\n"
         "    rm -rf -- \"$fresh\" && mkdir -p -- \"$fresh\" || return 1\n"
         "  fi\n"
         "  mkdir -p -- \"$(dirname -- \"$log\")\" || return 1\n"
         "  printf '%s\\n' \"$header\" > \"$log\"\n"
         "  \"$@\" < /dev/null >> \"$log\" 2>&1\n"
         "  status=$?\n"
         "  echo \"$status $start $(date +%s.%N)\" > \"$status_dir/$name\"\n"
         "  return $status\n"
         "}\n";
}

// LogHeader without its newline (printf adds it).
std::string HeaderLine(const std::vector<std::string>& args) {
  std::string h = LogHeader(args);
  h.pop_back();
  return h;
}

std::string TaskCall(const EvalTask& t, const std::string& status_name) {
  std::string line = "run_task " + ShellQuote(status_name) + " " + ShellQuote(t.fresh_dir) + " " +
                     ShellQuote(t.log) + " " + ShellQuote(HeaderLine(t.args));
  for (const auto& a : t.args) line += " " + ShellQuote(a);
  return line;
}

std::string Header(const std::string& comment) {
  std::string h = "#!/bin/bash\n";
  std::istringstream in(comment);
  for (std::string l; std::getline(in, l);) h += "# " + l + "\n";
  return h;
}

bool ParseInt(const std::string& s, long long* out) {
  if (s.empty() || s.size() > 18) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  *out = std::stoll(s);
  return true;
}

std::string FirstWord(const std::string& s) {
  const size_t b = s.find_first_not_of(' ');
  if (b == std::string::npos) return "";
  const size_t e = s.find(' ', b);
  return s.substr(b, e == std::string::npos ? std::string::npos : e - b);
}

std::vector<std::string> SplitFields(const std::string& line, char sep) {
  std::vector<std::string> f(1);
  for (char c : line) {
    if (c == sep)
      f.emplace_back();
    else if (c != '\r')
      f.back() += c;
  }
  return f;
}

}  // namespace

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'')
      q += "'\\''";
    else
      q += c;
  }
  return q + "'";
}

std::string ArrayScript(const std::vector<EvalTask>& tasks, const std::string& stem,
                        const std::string& status_dir, const std::string& comment) {
  std::string s = Header(comment) + TaskFunction(status_dir);
  s += "case \"${SLURM_ARRAY_TASK_ID:?not a job array task}\" in\n";
  for (size_t i = 0; i < tasks.size(); ++i) {
    s += "  " + std::to_string(i) + ")  # " + tasks[i].label + "\n";
    s += "    " + TaskCall(tasks[i], stem + "_" + std::to_string(i)) + "\n";
    s += "    exit $? ;;\n";
  }
  s += "  *) echo \"no task $SLURM_ARRAY_TASK_ID in this array\" >&2; exit 2 ;;\n";
  s += "esac\n";
  return s;
}

std::string SerialScript(const std::vector<EvalTask>& tasks, const std::string& stem,
                         const std::string& status_dir, const std::string& comment) {
  std::string s = Header(comment) + TaskFunction(status_dir);
  s += "failed=0\n";
  for (size_t i = 0; i < tasks.size(); ++i) {
    s += "# " + tasks[i].label + "\n";
    s += TaskCall(tasks[i], stem + "_" + std::to_string(i)) + " || failed=1\n";
  }
  s += "exit $failed\n";
  return s;
}

std::string CheckScript(const std::vector<std::string>& dirs, const std::string& marker,
                        const std::vector<std::string>& executables, const std::string& report) {
  std::string s = Header(
      "Written by trailscope eval: the first job checks that the nodes see the evaluation's\n"
      "folders (a file written here must appear on the submitting machine) and binaries.");
  s += "host=$(hostname)\n";
  for (const auto& d : dirs)
    s += "echo \"$host\" > " + ShellQuote(d + "/" + marker) + " || { echo \"cannot write into " +
         d + " on $host\" >&2; exit 1; }\n";
  s += "echo \"$host\" > " + ShellQuote(report) + "\n";
  s += "missing=0\n";
  for (const auto& x : executables)
    s += "[ -x " + ShellQuote(x) + " ] || { echo \"not executable on $host: " + x +
         "\" >&2; missing=1; }\n";
  s += "exit $missing\n";
  return s;
}

std::vector<std::string> SbatchArgs(const SlurmOptions& o, const SbatchJob& job) {
  std::vector<std::string> a = {"sbatch",
                                "--parsable",
                                "--job-name=" + job.name,
                                "--output=" + job.out,
                                "--error=" + job.err,
                                "--chdir=" + job.chdir};
  if (!job.tag.empty()) a.push_back("--comment=" + job.tag);
  if (!job.array.empty())
    a.push_back("--array=" + job.array +
                (o.max_running > 0 ? "%" + std::to_string(o.max_running) : ""));
  if (!job.dependency.empty()) {
    a.push_back("--dependency=" + job.dependency);
    a.push_back("--kill-on-invalid-dep=yes");  // never wait on a job that failed
  }
  if (job.exclusive) {
    a.push_back("--exclusive");
    a.push_back("--nodes=1");
  }
  if (!o.partition.empty()) a.push_back("--partition=" + o.partition);
  if (!o.account.empty()) a.push_back("--account=" + o.account);
  if (!o.time.empty()) {
    const long long t = ParseSlurmTime(o.time);
    if (job.time_multiple > 1 && t > 0)
      a.push_back("--time=" + FormatSlurmTime(t * job.time_multiple));
    else
      a.push_back("--time=" + o.time);
  }
  if (job.per_task_resources && o.cpus_per_task > 0)
    a.push_back("--cpus-per-task=" + std::to_string(o.cpus_per_task));
  if (!o.mem.empty()) a.push_back("--mem=" + o.mem);
  a.push_back(job.script);
  return a;
}

std::string EvalJobTag(const std::string& output) { return "trailscope-eval:" + output; }

long long ParseSbatchJobId(const std::string& out) {
  std::string s = out;
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  const size_t semi = s.find(';');
  if (semi != std::string::npos) s = s.substr(0, semi);
  long long id = 0;
  return ParseInt(s, &id) ? id : -1;
}

std::string FormatSlurmTime(long long seconds) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%lld-%02lld:%02lld:%02lld", seconds / 86400, seconds / 3600 % 24,
                seconds / 60 % 60, seconds % 60);
  return buf;
}

std::vector<QueueEntry> ParseSqueue(const std::string& text) {
  std::vector<QueueEntry> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto f = SplitFields(line, '|');
    if (f.size() < 3) continue;
    QueueEntry e;
    long long task = 0;
    if (!ParseInt(f[0], &e.job)) continue;
    if (ParseInt(f[1], &task))
      e.task = static_cast<int>(task);
    else if (f[1] != "N/A")
      continue;
    e.state = FirstWord(f[2]);
    if (e.state.empty()) continue;
    if (f.size() > 3) e.node = f[3];
    if (f.size() > 4) e.reason = f[4];
    out.push_back(e);
  }
  return out;
}

std::vector<QueueEntry> ParseSacct(const std::string& text) {
  std::vector<QueueEntry> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto f = SplitFields(line, '|');
    if (f.size() < 2) continue;
    QueueEntry e;
    const size_t us = f[0].find('_');
    long long task = 0;
    if (!ParseInt(f[0].substr(0, us), &e.job)) continue;  // also skips "12.batch" steps
    if (us != std::string::npos) {
      if (!ParseInt(f[0].substr(us + 1), &task)) continue;  // "12_[3-5]": not started, skipped
      e.task = static_cast<int>(task);
    }
    e.state = FirstWord(f[1]);
    if (e.state.empty()) continue;
    if (f.size() > 2 && f[2] != "None assigned") e.node = f[2];
    out.push_back(e);
  }
  return out;
}

bool IsFinalState(const std::string& s) {
  return s == "COMPLETED" || s == "FAILED" || s == "CANCELLED" || s == "TIMEOUT" ||
         s == "OUT_OF_MEMORY" || s == "NODE_FAIL" || s == "BOOT_FAIL" || s == "DEADLINE" ||
         s == "PREEMPTED" || s == "REVOKED" || s == "SPECIAL_EXIT";
}

bool IsActiveState(const std::string& s) {
  return s == "RUNNING" || s == "CONFIGURING" || s == "COMPLETING" || s == "SUSPENDED" ||
         s == "STOPPED" || s == "SIGNALING" || s == "STAGE_OUT" || s == "RESIZING";
}

}  // namespace trailscope::eval
