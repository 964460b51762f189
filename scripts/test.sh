#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Sets up a fresh Debian machine, builds vibroimpact and runs every test: what CI (.ci/run)
# does. Two builds:
#  1. release (-O3) with warnings as errors: every test, the examples, the consumer project;
#  2. sanitize (ASan + UBSan, -O1, halt on the first finding, unity groups), warnings as
#     errors: the test suite again, without the shipped example runs (label "example", see
#     README "Habits"); it compiles while the release tests and the mutants run.
# Each phase prints its time; README "Habits" has the budget of a cold run.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS=0
phase_start=0
phase() {  # prints the time of the phase that just ended, and the total
  echo "test.sh: $1 in $((SECONDS - phase_start)) s (total ${SECONDS} s)"
  phase_start=$SECONDS
}
./scripts/install-deps.sh build
phase "build dependencies"
# The packages only the tests and the fuzz phase use (gnuplot, chromium, octave, clang) are
# downloaded and unpacked while the release build compiles; ctest waits for them.
mkdir -p build
./scripts/install-deps.sh run >build/install-deps-run.log 2>&1 &
run_deps=$!
# ctest of a preset. Tests skip (exit 77, GTEST_SKIP) where a tool is missing, so under CI a
# skip means scripts/install-deps.sh lacks a package: it fails the run. cli.disk_full may skip
# where the machine forbids mounting a tmpfs, which no package changes.
run_ctest() {
  local log="build/ctest-$1.log"
  ctest --preset "$1" | tee "$log"
  if [ "${CI:-}" = true ]; then
    local skipped
    skipped=$(grep -E '\(Skipped\)' "$log" | grep -v 'cli\.disk_full' || true)
    if [ -n "$skipped" ]; then
      echo "test.sh: tests skipped under CI (a package missing from scripts/install-deps.sh?):"
      echo "$skipped"
      exit 1
    fi
  fi
}
jobs=$(nproc)
# A compiler cache makes a second run on the same machine (CI after a session) rebuild only
# what changed; paths are taken relative to the checkout, so any clone of it shares the cache.
# Depend mode keys on the compiler's own -MD list instead of running the preprocessor a second
# time: a miss (every file of a cold run) costs little more than the compile itself.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD" CCACHE_DEPEND=${CCACHE_DEPEND:-1}
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

cmake --preset release -DVIBROIMPACT_WERROR=ON "${launcher[@]}"
cmake --build --preset release -j"$jobs"
phase "release build"

# The sanitizer tree compiles from here on in the background at a lower priority (nice 10):
# the release tests and the mutants come first, and the compiler takes the core time they leave
# idle (the wait for the test packages, tests waiting on their child processes, the tail of
# ctest's queue). Its output goes to build/sanitize-build.log, printed if it fails.
cmake --preset sanitize -DVIBROIMPACT_WERROR=ON "${launcher[@]}" >build/sanitize-configure.log
nice -n 10 cmake --build --preset sanitize -j"$jobs" >build/sanitize-build.log 2>&1 &
sanitize_build=$!
trap 'kill "$sanitize_build" 2>/dev/null || true' EXIT

wait "$run_deps" || { cat build/install-deps-run.log; echo "test.sh: install-deps.sh run failed"; exit 1; }
tail -1 build/install-deps-run.log
phase "waiting for the test dependencies"
run_ctest release
phase "release tests"

# 3. The case-file mutation test (no crash, no hang, no internal error) on the release binary,
#    one mutant per core at a time. The bound is 40 s: the slowest mutants (0038, 0689) need
#    6 and 11 s of CPU and passed 20 s on a busy machine; a hang is caught either way.
./scripts/mutate-cases.sh build/release/vibroimpact "${MUTANTS:-1000}" 40
phase "mutants"

wait "$sanitize_build" || { tail -100 build/sanitize-build.log; echo "test.sh: sanitizer build failed"; exit 1; }
trap - EXIT
tail -1 build/sanitize-build.log
phase "rest of the sanitizer build"
run_ctest sanitize
phase "sanitizer tests"

# 4. A short libFuzzer run of each input reader (clang, ASan + UBSan; builds only the fuzz
#    targets and the layers they read with): a crash, hang or out-of-memory input fails CI and
#    prints the reproducer's path. FUZZ_SECONDS=0 skips the phase.
if [ "${FUZZ_SECONDS:-30}" -gt 0 ]; then
  ./scripts/fuzz.sh "${FUZZ_SECONDS:-30}"
fi
phase "fuzz build and runs"
echo "test.sh: everything in ${SECONDS} s"
