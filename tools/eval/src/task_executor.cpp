// The stop request and the progress line shared by the executors (task_executor.h).
#include "trailscope/eval/task_executor.h"

#include <atomic>
#include <cstdio>
#include <cstring>

namespace trailscope::eval {
namespace {

// Lock-free, so setting it from a signal handler is safe.
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set from a signal handler");

}  // namespace

void RequestStop() { g_stop.store(true); }
bool StopRequested() { return g_stop.load(); }
void ClearStopRequest() { g_stop.store(false); }

std::string LogHeader(const std::vector<std::string>& args) {
  // Characters no POSIX shell treats specially; any other word is single-quoted.
  constexpr char kBare[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_./=:,+-@%";
  std::string line = "$";
  for (const auto& a : args) {
    const bool bare = !a.empty() && a.find_first_not_of(kBare) == std::string::npos;
    if (bare) {
      line += " " + a;
      continue;
    }
    line += " '";
    for (char c : a) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += "'";
  }
  return line + "\n";
}

std::string FormatProgress(const TaskCounts& runs, double elapsed_s) {
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "eval: runs %d/%d done (%d failed), %d running, %d pending, %.0f s elapsed",
                runs.done, runs.total, runs.failed, runs.running, runs.pending, elapsed_s);
  std::string line = buf;
  if (runs.done > 0) {  // no estimate before the first run has ended
    std::snprintf(buf, sizeof(buf), ", ETA %.0f s",
                  elapsed_s / runs.done * (runs.total - runs.done));
    line += buf;
  }
  return line;
}

}  // namespace trailscope::eval
