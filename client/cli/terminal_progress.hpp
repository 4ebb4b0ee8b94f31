#pragma once
// A one-line progress report on stderr for long remote work ("refine: 37/128 candidates, 9
// feasible, 12.3 s"), drawn only when stderr is a terminal — piped or redirected output stays
// quiet — at most ten times a second, and erased when done.

#include <chrono>
#include <cstddef>
#include <string>

namespace frogger::cli {

class TerminalProgress {
 public:
  /// `what` leads the line, `total` is the work's size. Active iff stderr is a TTY.
  TerminalProgress(std::string what, std::size_t total);
  ~TerminalProgress();
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;

  bool active() const { return active_; }
  /// `done` of the total are answered, `feasible` of them feasible.
  void update(std::size_t done, std::size_t feasible);

 private:
  void draw(std::size_t done, std::size_t feasible);

  std::string what_;
  std::size_t total_;
  bool active_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool drawn_ = false;
};

}  // namespace frogger::cli
