// Everything a report does after the handler starts is async-signal-safe: fixed buffers, write(2),
// open(2), fsync(2), rename(2), clock_gettime(2). No stdio, no allocation, no locks.
#include <fcntl.h>
#include <trailscope/host/crash_report.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>

namespace trailscope::host {

namespace {

thread_local const ActivityScope* t_current = nullptr;
thread_local bool t_main = false;
std::atomic<const ActivityScope*> g_main_activity{nullptr};
std::atomic<int64_t> g_frames{0}, g_keyframes{0};
std::atomic<bool> g_reported{false};

char g_summary[4096], g_summary_tmp[4096 + 32];
timespec g_start{};
char g_alt_stack[1 << 16];

// A fixed-size text buffer that silently stops at its end.
struct Text {
  char data[8192];
  size_t n = 0;
  void add(const char* s) {
    while (s && *s && n + 1 < sizeof data) data[n++] = *s++;
  }
  void add_int(int64_t v) {
    char digits[24];
    int k = 0;
    const bool neg = v < 0;
    uint64_t u = neg ? 0 - static_cast<uint64_t>(v) : static_cast<uint64_t>(v);
    do digits[k++] = static_cast<char>('0' + u % 10), u /= 10;
    while (u && k < 23);
    if (neg) add("-");
    while (k > 0 && n + 1 < sizeof data) data[n++] = digits[--k];
  }
  // A JSON string's body: quotes, backslashes and control characters escaped.
  void add_json(const char* s) {
    static const char hex[] = "0123456789abcdef";
    for (; s && *s && n + 7 < sizeof data; ++s) {
      const unsigned char c = static_cast<unsigned char>(*s);
      if (c == '"' || c == '\\') {
        data[n++] = '\\', data[n++] = static_cast<char>(c);
      } else if (c < 0x20) {
        const char esc[7] = {'\\', 'u', '0', '0', hex[c >> 4], hex[c & 15], 0};
        add(esc);
      } else {
        data[n++] = static_cast<char>(c);
      }
    }
  }
  const char* c_str() {
    data[n] = 0;
    return data;
  }
};

void write_all(int fd, const char* s, size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, s, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return;
    s += k, n -= static_cast<size_t>(k);
  }
}

const char* signal_text(int sig) {
  switch (sig) {
    case SIGSEGV:
      return "fatal signal SIGSEGV (invalid memory access)";
    case SIGBUS:
      return "fatal signal SIGBUS (bus error)";
    case SIGFPE:
      return "fatal signal SIGFPE (arithmetic error)";
    case SIGILL:
      return "fatal signal SIGILL (illegal instruction)";
    case SIGABRT:
      return "fatal signal SIGABRT (abort)";
    default:
      return "fatal signal";
  }
}

void on_fatal_signal(int sig, siginfo_t*, void*) {
  report_fatal(signal_text(sig), t_current);
  // SA_RESETHAND has put the default action back: raised again once this handler returns (or the
  // faulting instruction runs again), the signal ends the process with its own status.
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

ActivityScope::ActivityScope(const char* what_, const char* who_, int64_t seq_)
    : what(what_), who(who_), seq(seq_), prev_(t_current), main_(t_main) {
  t_current = this;
  if (main_) g_main_activity.store(this, std::memory_order_release);
}

ActivityScope::~ActivityScope() {
  t_current = prev_;
  if (main_) g_main_activity.store(prev_, std::memory_order_release);
}

void install_crash_report(const std::string& summary_path) {
  t_main = true;
  clock_gettime(CLOCK_MONOTONIC, &g_start);
  g_summary[0] = g_summary_tmp[0] = 0;
  if (!summary_path.empty() && summary_path.size() < sizeof g_summary) {
    std::snprintf(g_summary, sizeof g_summary, "%s", summary_path.c_str());
    std::snprintf(g_summary_tmp, sizeof g_summary_tmp, "%s.tmp-crash-%d", summary_path.c_str(),
                  static_cast<int>(getpid()));
  }
  stack_t ss{};
  ss.ss_sp = g_alt_stack, ss.ss_size = sizeof g_alt_stack;
  sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_sigaction = on_fatal_signal;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) sigaction(sig, &sa, nullptr);
}

void report_progress(int64_t frames, int64_t keyframes) {
  g_frames.store(frames, std::memory_order_relaxed);
  g_keyframes.store(keyframes, std::memory_order_relaxed);
}

void report_fatal(const char* reason, const ActivityScope* a) {
  if (g_reported.exchange(true)) return;  // one report: a second fault inside it stays silent
  if (!a) a = g_main_activity.load(std::memory_order_acquire);
  Text msg;
  msg.add(reason);
  if (a) {
    msg.add(" in "), msg.add(a->who), msg.add(" during "), msg.add(a->what);
    if (a->seq >= 0) msg.add(" at frame "), msg.add_int(a->seq);
  }
  Text line;
  line.add("[trailscope] error: "), line.add(msg.c_str());
  if (g_summary[0]) line.add("; summary.json says so");
  line.add("\n");
  write_all(2, line.data, line.n);
  if (!g_summary[0]) return;
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  const int64_t ms =
      (now.tv_sec - g_start.tv_sec) * 1000 + (now.tv_nsec - g_start.tv_nsec) / 1000000;
  // The same keys as the runner's summary (records::WriteSummaryJson); no per-node timings.
  Text json;
  json.add("{\n  \"frames\": "), json.add_int(g_frames.load());
  json.add(",\n  \"keyframes\": "), json.add_int(g_keyframes.load());
  json.add(",\n  \"dropped\": 0,\n  \"wall_s\": "), json.add_int(ms / 1000), json.add(".");
  const int64_t frac = ms % 1000;
  if (frac < 100) json.add("0");
  if (frac < 10) json.add("0");
  json.add_int(frac);
  json.add(",\n  \"ok\": false,\n  \"error\": \""), json.add_json(msg.c_str());
  json.add("\",\n  \"nodes\": {}\n}\n");
  const int fd = ::open(g_summary_tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  write_all(fd, json.data, json.n);
  ::fsync(fd);
  ::close(fd);
  ::rename(g_summary_tmp, g_summary);
}

}  // namespace trailscope::host
