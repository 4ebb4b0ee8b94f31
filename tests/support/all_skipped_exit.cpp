// Linked into every GoogleTest binary (frogger_add_test): a binary that ran tests, failed none
// and skipped all of them exits 77, which CTest (SKIP_RETURN_CODE 77) reports as "Skipped"
// rather than "Passed". A binary that ran anything, or failed anything, keeps its exit status.

#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

namespace {

class AllSkippedExit : public ::testing::EmptyTestEventListener {
 public:
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override {
    const int ran = unit.test_to_run_count();
    if (unit.Passed() && ran > 0 && unit.skipped_test_count() == ran) {
      std::printf("all %d tests were skipped: exit status 77 (CTest: Skipped)\n", ran);
      std::fflush(stdout);
      std::fflush(stderr);
      std::_Exit(77);
    }
  }
};

// GoogleTest owns (and deletes) appended listeners.
[[maybe_unused]] const bool kRegistered = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new AllSkippedExit);
  return true;
}();

}  // namespace
