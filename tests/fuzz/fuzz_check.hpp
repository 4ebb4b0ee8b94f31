#pragma once
// Invariant checks for the libFuzzer harnesses: a violated invariant of a *successful* result
// is a wrong answer, reported like a crash (message on stderr, then abort(), which libFuzzer
// records as a crash and saves the input for).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/Core>

namespace frogger::fuzz {

[[noreturn]] inline void invariant_failed(const char* condition, const std::string& what,
                                          const char* file, int line) {
  std::fprintf(stderr, "%s:%d: invariant violated: %s (%s)\n", file, line, condition, what.c_str());
  std::fflush(stderr);
  std::abort();
}

template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& m) {
  return m.allFinite();
}

}  // namespace frogger::fuzz

/// Aborts (a fuzzer finding) when `condition` is false; `what` says which result broke it.
#define FUZZ_CHECK(condition, what)                                                 \
  do {                                                                              \
    if (!(condition)) ::frogger::fuzz::invariant_failed(#condition, (what), __FILE__, __LINE__); \
  } while (false)
