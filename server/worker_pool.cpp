#include "worker_pool.hpp"

#include <stdexcept>
#include <utility>

namespace frogger::server {

WorkerPool::WorkerPool(std::size_t num_threads, std::size_t queue_limit)
    : num_threads_(num_threads), queue_limit_(queue_limit) {
  if (num_threads == 0) throw std::invalid_argument("WorkerPool: num_threads must be >= 1");
  if (queue_limit == 0) throw std::invalid_argument("WorkerPool: queue_limit must be >= 1");
  threads_.reserve(num_threads);
  for (std::size_t i = 0; i < num_threads; ++i) threads_.emplace_back([this] { run_worker(); });
}

WorkerPool::~WorkerPool() { stop(); }

bool WorkerPool::try_submit(std::vector<Job>& jobs) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() + jobs.size() > queue_limit_) return false;
    for (Job& job : jobs) queue_.push_back(std::move(job));
  }
  jobs.clear();
  work_available_.notify_all();
  return true;
}

bool WorkerPool::try_submit(Job job) {
  std::vector<Job> one;
  one.push_back(std::move(job));
  return try_submit(one);
}

void WorkerPool::stop() {
  std::lock_guard stop_lock(stop_mutex_);
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_available_.notify_all();
  for (std::thread& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
}

std::size_t WorkerPool::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

std::size_t WorkerPool::busy() const {
  std::lock_guard lock(mutex_);
  return busy_;
}

void WorkerPool::run_worker() {
  std::unique_lock lock(mutex_);
  for (;;) {
    work_available_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping and drained
    Job job = std::move(queue_.front());
    queue_.pop_front();
    ++busy_;
    lock.unlock();
    job();
    job = nullptr;  // release captured state outside the lock
    lock.lock();
    --busy_;
  }
}

}  // namespace frogger::server
