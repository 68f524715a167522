#include "write_queue.h"

#include <exception>

namespace trailscope::builtin {

WriteQueue::WriteQueue(size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {
  thread_ = std::thread([this] { Run(); });
}

WriteQueue::~WriteQueue() { Finish(); }

void WriteQueue::Submit(Job job) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (stopping_) {
    lock.unlock();
    RunJob(job);
    return;
  }
  changed_.wait(lock, [&] { return jobs_.size() < capacity_; });
  jobs_.push_back(std::move(job));
  changed_.notify_all();
}

std::string WriteQueue::Error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

std::string WriteQueue::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  return Error();
}

void WriteQueue::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping, and every job has run
    Job job = std::move(jobs_.front());
    jobs_.pop_front();
    changed_.notify_all();  // a waiting Submit has room
    lock.unlock();
    RunJob(job);
    lock.lock();
  }
}

void WriteQueue::RunJob(Job& job) {
  std::string error;
  bool ok = false;
  try {
    ok = job(&error);
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown exception in a write";
  }
  if (ok) return;
  if (error.empty()) error = "a write failed";
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = error;
}

}  // namespace trailscope::builtin
