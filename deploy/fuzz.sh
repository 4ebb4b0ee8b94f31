#!/usr/bin/env bash
# The fuzz stage of the README's test command (deploy/test.sh calls it): builds the libFuzzer
# harnesses of tests/fuzz with clang in build/fuzz (only they and the libraries they reach,
# instrumented with ASan + UBSan), replays each harness's regression inputs
# (tests/fuzz/regressions/<harness>/), then fuzzes each for FROGGER_FUZZ_SECONDS (default 60)
# from its checked-in seed corpus. Fails on any crash, leak, timeout, out-of-memory or broken
# invariant, and prints the executions per harness.
#
#   FROGGER_FUZZ_SECONDS=1800 ./deploy/fuzz.sh            # a longer run (README "Fuzzing")
#   FROGGER_FUZZ_HARNESSES="requests" ./deploy/fuzz.sh    # a subset
#   FROGGER_FUZZ_JOBS=4 ./deploy/fuzz.sh                  # parallel fuzzing processes
#
# New inputs go to build/fuzz/corpus/<harness> (kept between local runs, never into the
# checked-in corpus); a finding is saved under build/fuzz/artifacts/<harness>/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

seconds=${FROGGER_FUZZ_SECONDS:-60}
fuzz_jobs=${FROGGER_FUZZ_JOBS:-1}
read -r -a harnesses <<<"${FROGGER_FUZZ_HARNESSES:-mesh_loader robot_model requests}"
build=$root/build/fuzz

if [ "${FROGGER_FUZZ_SKIP_DEPS:-0}" != 1 ]; then ./deploy/install-deps.sh; fi

echo "== fuzz build (clang, libFuzzer + ASan + UBSan) in build/fuzz"
mkdir -p "$build"
cmake -S . -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DFROGGER_WERROR=ON \
  -DFROGGER_BUILD_FUZZERS=ON -DFROGGER_BUILD_TESTS=OFF -DFROGGER_BUILD_BENCHMARKS=OFF \
  -DFROGGER_WITH_MUJOCO=OFF >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$(nproc)" --target frogger_fuzzers

export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# LeakSanitizer: the third-party suppressions of the sanitizer stage plus assimp's leaks on its
# own error paths (tests/unit/object/lsan_assimp.supp); LSan takes one file.
cat "$root/deploy/lsan-third-party.supp" "$root/tests/unit/object/lsan_assimp.supp" >"$build/lsan.supp"
export LSAN_OPTIONS=suppressions=$build/lsan.supp

# Per harness: -max_len (bytes), -timeout (s per input), -rss_limit_mb.
declare -A max_len=([mesh_loader]=8192 [robot_model]=32768 [requests]=4096)
declare -A timeout=([mesh_loader]=10 [robot_model]=10 [requests]=5)
rss_limit_mb=2048

# A throwaway working directory: a loader that followed a relative external reference (glTF
# uri, OBJ mtllib) would find nothing here, and nothing it writes lands in the tree.
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# The sum (or max) of a libFuzzer final statistic over a log (one per process); 0 when absent.
fuzz_stat() {
  { grep -hoE "stat::$2: *[0-9]+" "$1" || true; } |
    awk -v mode="$3" '{v = $NF; s += v; if (v > m) m = v} END {print (mode == "max" ? m : s) + 0}'
}

failed=()
summary=()
for h in "${harnesses[@]}"; do
  bin=$build/tests/fuzz/frogger_fuzz_$h
  [ -x "$bin" ] || { echo "fuzz: no harness '$h' ($bin)"; exit 1; }
  corpus=$build/corpus/$h
  artifacts=$build/artifacts/$h
  log=$build/fuzz-$h.log
  mkdir -p "$corpus" "$artifacts"
  dict=()
  [ -f "$root/tests/fuzz/$h.dict" ] && dict=(-dict="$root/tests/fuzz/$h.dict")
  common=(-max_len="${max_len[$h]}" -timeout="${timeout[$h]}" -rss_limit_mb="$rss_limit_mb"
          -artifact_prefix="$artifacts/")

  regressions=("$root"/tests/fuzz/regressions/"$h"/*)
  if [ -e "${regressions[0]}" ]; then
    echo "== fuzz $h: replaying ${#regressions[@]} regression input(s)"
    if ! (cd "$scratch" && "$bin" "${common[@]}" "${regressions[@]}") >"$log.regressions" 2>&1; then
      tail -n 60 "$log.regressions"
      failed+=("$h (regression input)")
      summary+=("$h: a regression input fails (log $log.regressions)")
      continue
    fi
  fi

  echo "== fuzz $h: ${seconds} s, ${fuzz_jobs} process(es)"
  parallel=()
  [ "$fuzz_jobs" -gt 1 ] && parallel=(-jobs="$fuzz_jobs" -workers="$fuzz_jobs")
  status=0
  (cd "$scratch" && "$bin" "${common[@]}" "${dict[@]}" "${parallel[@]}" -max_total_time="$seconds" \
      -print_final_stats=1 "$corpus" "$root/tests/fuzz/corpus/$h") >"$log" 2>&1 || status=$?
  if [ "$fuzz_jobs" -gt 1 ]; then cat "$scratch"/fuzz-*.log >>"$log" 2>/dev/null || true; fi
  runs=$(fuzz_stat "$log" number_of_executed_units sum)
  peak=$(fuzz_stat "$log" peak_rss_mb max)
  added=$(fuzz_stat "$log" new_units_added sum)
  line="$h: $runs executions in ${seconds} s, peak RSS ${peak} MB, $added new inputs, exit $status"
  summary+=("$line")
  echo "$line"
  if [ "$status" -ne 0 ]; then
    grep -E 'ERROR:|SUMMARY:|invariant violated|Test unit written|deadly signal|timeout|out-of-memory' "$log" | head -n 20 || true
    tail -n 40 "$log"
    failed+=("$h")
  fi
done

echo "== fuzz summary"
printf '  %s\n' "${summary[@]}"
if [ "${#failed[@]}" -ne 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (inputs under build/fuzz/artifacts/, logs build/fuzz/fuzz-*.log)"
  exit 1
fi
