#pragma once
// The fixed markers a skip message must carry for the test command's skip guard
// (tests/check_skips.py) to accept it: a skip for any other reason fails the test command.
// GTEST_SKIP() << FROGGER_SKIP_SHARED_ABSENT << " no " << path;

/// The optional ../shared data is not checked out beside the repository.
#define FROGGER_SKIP_SHARED_ABSENT "[documented skip: ../shared absent]"
/// Allocation counting replaces operator new, which the sanitizer runtime owns.
#define FROGGER_SKIP_SANITIZER "[documented skip: sanitizer build]"
