#pragma once
// WorkerPool: a fixed set of worker threads fed by one bounded FIFO queue of per-candidate jobs.
// Admission is all-or-nothing per batch, so a request either gets all of its candidates queued
// or is refused (RESOURCE_EXHAUSTED upstream) without leaving half a batch behind.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace frogger::server {

class WorkerPool {
 public:
  using Job = std::function<void()>;

  /// Starts `num_threads` (≥ 1) workers; at most `queue_limit` (≥ 1) jobs wait at any time
  /// (jobs being run do not count).
  WorkerPool(std::size_t num_threads, std::size_t queue_limit);
  /// Runs every job already queued, then joins the workers.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Queues all of `jobs` or none: false when they do not fit under the queue limit or the pool
  /// is stopping. Jobs must not throw (an escaping exception terminates the process).
  bool try_submit(std::vector<Job>& jobs);
  bool try_submit(Job job);

  /// Stops accepting jobs, runs the queued ones and joins the workers. Idempotent.
  void stop();

  std::size_t num_threads() const { return num_threads_; }
  std::size_t queue_limit() const { return queue_limit_; }
  std::size_t queued() const;
  std::size_t busy() const;

 private:
  void run_worker();

  const std::size_t num_threads_;
  const std::size_t queue_limit_;
  std::mutex stop_mutex_;  ///< serialises stop() callers around the joins
  mutable std::mutex mutex_;
  std::condition_variable work_available_;
  std::deque<Job> queue_;
  std::size_t busy_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace frogger::server
