#include "terminal_progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace frogger::cli {

TerminalProgress::TerminalProgress(std::string what, std::size_t total)
    : what_(std::move(what)),
      total_(total),
      active_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  if (active_) draw(0, 0);
}

TerminalProgress::~TerminalProgress() {
  if (active_ && drawn_) {
    std::fputs("\r\033[K", stderr);  // erase the line: the command's own report follows
    std::fflush(stderr);
  }
}

void TerminalProgress::update(std::size_t done, std::size_t feasible) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done, feasible);
}

void TerminalProgress::draw(std::size_t done, std::size_t feasible) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(stderr, "\r\033[K%s: %zu/%zu, %zu feasible, %.1f s", what_.c_str(), done, total_, feasible, seconds);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace frogger::cli
