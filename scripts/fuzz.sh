#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets of the input readers (preset fuzz: clang, ASan + UBSan) and runs
# each for SECONDS (default 30) from the seed corpus tests/fuzz/corpus/NAME (copied, so the
# repository's corpus is not changed). A crash, sanitizer report, unexpected exception or a
# hang (-timeout=10 s per input) fails the script; the reproducer is left in build/fuzz/findings.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "${JOBS:-2}"
mkdir -p build/fuzz/findings
status=0
for name in case_file units measurement_csv mass_table_csv design_spec sweep_record; do
  work=build/fuzz/corpus/$name
  rm -rf "$work" && mkdir -p "$work" && cp tests/fuzz/corpus/$name/* "$work/"
  echo "fuzz: $name for ${seconds} s"
  if ! build/fuzz/tests/fuzz/fuzz_$name "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix=build/fuzz/findings/$name- -print_final_stats=1 2>build/fuzz/$name.log; then
    echo "fuzz: $name FAILED (log build/fuzz/$name.log, reproducer build/fuzz/findings/$name-*)"
    tail -30 build/fuzz/$name.log
    status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" build/fuzz/$name.log | tr '\n' ' '
    echo
  fi
done
exit $status
