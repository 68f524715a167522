// Stage timer of the core's result structs: CPU time of the calling thread, in ms. CPU time (not
// wall time) so the per-stage numbers stay meaningful on a loaded machine; the framework measures
// each node's wall time itself.
#pragma once

#include <ctime>

namespace trailscope::ground_ransac {

class StageClock {
 public:
  StageClock() : start_(Now()) {}
  double ElapsedMs() const { return Now() - start_; }
  void Restart() { start_ = Now(); }

 private:
  static double Now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
  }
  double start_;
};

}  // namespace trailscope::ground_ransac
