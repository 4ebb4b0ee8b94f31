#!/usr/bin/env bash
# The README's test command: installs dependencies, then builds and runs the whole test suite
# twice — an optimized build with -Werror (all tests), and an ASan+UBSan build (unit tests).
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh
jobs=$(nproc)

echo "== optimized build (RelWithDebInfo, -Werror)"
cmake -S . -B build/test -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFROGGER_WERROR=ON
cmake --build build/test -j "$jobs"
# Among the tests: python_client_wheel builds the frogger_client wheel (stubs generated from
# proto/), installs it into a fresh venv (--system-site-packages, pip --no-build-isolation
# --no-deps) under build/test, and the python_* tests then run in that venv, outside the source
# tree, against frogger-server processes they start on 127.0.0.1 (tests/unit/python).
ctest --test-dir build/test --output-on-failure -j "$jobs" | tee build/test/ctest-output.txt
# Fails on any skip without a documented reason (tests/check_skips.py).
python3 tests/check_skips.py build/test/ctest-output.txt build/test/Testing/Temporary/LastTest.log

if [ "${FROGGER_SKIP_SANITIZERS:-0}" != 1 ]; then
  echo "== sanitizer build (ASan + UBSan, unit tests)"
  cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
    -DFROGGER_SANITIZE=ON -DFROGGER_WERROR=ON -DFROGGER_BUILD_BENCHMARKS=OFF
  cmake --build build/asan -j "$jobs"
  # A failed test is run once more (its first failure is still printed): sanitized binaries on
  # a loaded 2-core machine can miss the wall-clock bounds a few server tests assert.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    LSAN_OPTIONS=suppressions=$PWD/deploy/lsan-third-party.supp \
    ctest --test-dir build/asan --output-on-failure -j "$jobs" -L unit --repeat until-pass:2 | tee build/asan/ctest-output.txt
  python3 tests/check_skips.py build/asan/ctest-output.txt build/asan/Testing/Temporary/LastTest.log
fi

# Fuzz stage (tests/fuzz, deploy/fuzz.sh): a clang build of the libFuzzer harnesses only, then
# FROGGER_FUZZ_SECONDS (default 60) of fuzzing per harness; any finding fails the command.
if [ "${FROGGER_SKIP_FUZZ:-0}" != 1 ]; then
  echo "== fuzz stage (libFuzzer, ${FROGGER_FUZZ_SECONDS:-60} s per harness)"
  FROGGER_FUZZ_SKIP_DEPS=1 ./deploy/fuzz.sh
fi
