// WriteQueue: sink_run's slow writes (image encoding, the overlay video, keyframe files) run in
// order on one thread of their own, so that the node's process() only hands them over (issue 16:
// sink_run <= 2 ms a frame). The queue is bounded: Submit waits while it holds `capacity` jobs, so
// a writer slower than the frames holds the graph back instead of growing without end or dropping
// output. Nothing is lost: Finish() — and the destructor, on any path that never reaches it — runs
// every job submitted before it returns. The first failed job's error is kept and returned by
// Error()/Finish(); the jobs after it still run (each writes what it can).
#pragma once

#include <trailscope/status.h>

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace trailscope::builtin {

class WriteQueue {
 public:
  // A job returns false and sets its error when it could not write.
  using Job = std::function<bool(std::string* error)>;

  explicit WriteQueue(size_t capacity);
  ~WriteQueue();  // Finish()
  WriteQueue(const WriteQueue&) = delete;
  WriteQueue& operator=(const WriteQueue&) = delete;

  // Queues `job`, waiting while the queue is full. After Finish() the job runs on the caller.
  void Submit(Job job);
  // The first error of a job run so far (empty when none).
  std::string Error() const;
  // Waits until every job submitted has run, then ends the thread; the first error, as Error().
  // Safe to call more than once.
  std::string Finish();

 private:
  void Run();
  void RunJob(Job& job);

  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  bool stopping_ = false;
  std::string error_;
  std::thread thread_;
};

}  // namespace trailscope::builtin
