#pragma once
// OutcomeQueue: where the worker jobs of one request deliver their outcomes, in completion
// order, and where the request's handler thread picks them up (all at the end for Refine, one by
// one for the streaming RPCs). Shared by the handler and the jobs through a shared_ptr, so a
// handler may return (cancelled, failed) while jobs of its batch are still finishing.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <utility>

#include "candidate_solver.hpp"

namespace frogger::server {

class OutcomeQueue {
 public:
  /// Called by a job when it is done.
  void push(SolveOutcome outcome) {
    {
      std::lock_guard lock(mutex_);
      ready_.push_back(std::move(outcome));
    }
    ready_changed_.notify_all();
  }

  /// The next outcome, waiting at most `timeout` (the handler polls for cancellation between
  /// waits).
  std::optional<SolveOutcome> pop_for(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!ready_changed_.wait_for(lock, timeout, [this] { return !ready_.empty(); })) {
      return std::nullopt;
    }
    SolveOutcome outcome = std::move(ready_.front());
    ready_.pop_front();
    return outcome;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_changed_;
  std::deque<SolveOutcome> ready_;
};

}  // namespace frogger::server
