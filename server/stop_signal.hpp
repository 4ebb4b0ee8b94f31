#pragma once
// StopSignal: how a request tells its queued and running per-candidate jobs to stop early —
// set when the client cancels or the deadline passes (never because another candidate failed:
// each candidate's failure is its own result).
// Solvers poll stop_requested() between iterations; queued jobs check it before starting.

#include <atomic>
#include <chrono>

namespace frogger::server {

class StopSignal {
 public:
  using Clock = std::chrono::steady_clock;

  /// `deadline`: the request's deadline (time_point::max() when it has none).
  explicit StopSignal(Clock::time_point deadline = Clock::time_point::max())
      : deadline_(deadline) {}

  void request_stop() { stopped_.store(true, std::memory_order_relaxed); }

  /// True once request_stop() was called or the deadline has passed.
  bool stop_requested() const {
    return stopped_.load(std::memory_order_relaxed) || Clock::now() >= deadline_;
  }

  Clock::time_point deadline() const { return deadline_; }

  /// The explicit stop flag alone (not the deadline), for engine loops that poll an atomic
  /// (RefineControls::cancel); deadlines reach them as time limits.
  const std::atomic<bool>* flag() const { return &stopped_; }

 private:
  std::atomic<bool> stopped_{false};
  const Clock::time_point deadline_;
};

}  // namespace frogger::server
