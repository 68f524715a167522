// Subprocesses of `trailscope eval` (internal): commands with their output in a log file (the
// runs), and short commands whose output is read back (sbatch, squeue, scancel).
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

namespace trailscope::eval {

// Runs argv with stdin from /dev/null and stdout + stderr into `log_path` (created, truncated) and
// waits for it. `started(pid)` is called once it runs (so a stop can signal it). Returns the exit
// status, or -1 when it could not start or was killed by a signal; *state is "exit N" or
// "signal N", *error says what went wrong (empty for exit 0).
int RunLogged(const std::vector<std::string>& args, const std::string& log_path, bool append,
              std::string* state, std::string* error,
              const std::function<void(pid_t)>& started = nullptr);

struct CapturedOutput {
  int status = -1;  // exit status; -1 when it could not start or died from a signal
  std::string out, err;
};
// Runs argv (found on the PATH when args[0] has no '/'), stdin from /dev/null, and returns what
// it printed.
CapturedOutput Capture(const std::vector<std::string>& args);

// The absolute path of `name` on $PATH, or "" when it is not there (or not executable).
std::string FindOnPath(const std::string& name);

// The last `n` lines of a text file joined with " / " ("" when it is missing or empty).
std::string LastLines(const std::string& path, int n);

}  // namespace trailscope::eval
