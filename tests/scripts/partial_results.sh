#!/bin/sh
# SPDX-License-Identifier: MIT
# Partial results on an early end: `regime` and `design` get SIGINT (Ctrl-C) while their
# starts / envelope points run; each must exit 1 having written what finished, with the status
# "stopped_early" and the reason, not end with nothing written (the behaviour before).
# The moment: after WAIT seconds, when the run is well inside its starts (about 20000 starts of
# a few ms each once captured, or 80 envelope points of ~0.5 s each) and before its end.
# With FAIL_ALLOC_LIB (tests/support/fail_alloc.cpp), `regime` also runs out of memory (an
# injected std::bad_alloc in the first start's 2000-period window; later starts are captured
# early and allocate less): exit 1 with regime.json saying so, not exit 3 with nothing written
# (the behaviour before).
# Usage: partial_results.sh VIBROIMPACT_CLI EXAMPLES_DIR WORK_DIR [FAIL_ALLOC_LIB DYNAMIC_CLI]
# (DYNAMIC_CLI: the same commands dynamically linked, for the LD_PRELOAD runs)
set -u
cli=$1 examples=$2 work=$3 fail_alloc=${4:-} preload_cli=${5:-$1}
wait_s=${WAIT:-3}
rm -rf "$work" && mkdir -p "$work" || exit 1
fail=0

# $1 name, $2 json file, then the command; SIGINT after wait_s, expects exit 1 and the status.
interrupt() {
  name=$1 json=$2
  shift 2
  # A background job of a script starts with SIGINT ignored: give it the default, as a terminal would.
  env --default-signal=INT "$@" >"$work/$name.out" 2>"$work/$name.err" &
  pid=$!
  sleep "$wait_s"
  if ! kill -INT "$pid" 2>/dev/null; then
    echo "$name: ended before the interrupt (raise its work)"; fail=1; return
  fi
  wait "$pid"
  rc=$?
  if [ "$rc" -ne 1 ]; then echo "$name: exit $rc, expected 1"; cat "$work/$name.err"; fail=1; return; fi
  if [ ! -s "$json" ]; then echo "$name: $json not written"; fail=1; return; fi
  if ! grep -q '"status": "stopped_early"' "$json"; then echo "$name: no stopped_early status in $json"; fail=1; return; fi
  if ! grep -q '"status_message": "interrupted' "$json"; then echo "$name: no reason in $json"; fail=1; return; fi
  grep -q "partial results written" "$work/$name.err" || { echo "$name: no message on stderr"; fail=1; return; }
  echo "$name: interrupted, partial results written ($(grep -m1 -oE '"starts": [0-9]+' "$json"))"
}

interrupt regime "$work/regime/regime.json" "$cli" regime "$examples/paper_constant_mass.toml" --starts 20000 \
  --threads 1 --no-plots -o "$work/regime"
# The finished starts are there: at least one attractor, fewer starts than planned.
if [ -s "$work/regime/regime.json" ]; then
  starts=$(grep -m1 -oE '"starts": [0-9]+' "$work/regime/regime.json" | grep -o '[0-9]*$')
  planned=$(grep -m1 -oE '"planned_starts": [0-9]+' "$work/regime/regime.json" | grep -o '[0-9]*$')
  if [ "${starts:-0}" -lt 1 ] || [ "${starts:-0}" -ge "${planned:-0}" ]; then
    echo "regime: $starts of $planned starts: expected some but not all"; fail=1
  fi
  [ -s "$work/regime/attractor_1_cycle.csv" ] || { echo "regime: no attractor file"; fail=1; }
fi

interrupt design "$work/design/design.json" "$cli" design "$examples/paper_design.toml" --no-recommend \
  --threads 1 --no-plots -q -o "$work/design"
if [ -s "$work/design/design.json" ]; then
  grep -q '"INCOMPLETE' "$work/design/design.json" || { echo "design: verdict not INCOMPLETE"; fail=1; }
fi

if [ -n "$fail_alloc" ]; then
  # The 2nd allocation of 1 MB or more (a steady window of 2000 periods) fails.
  FAIL_ALLOC_ABOVE_BYTES=1000000 FAIL_ALLOC_NTH=${FAIL_NTH:-2} LD_PRELOAD=$fail_alloc "$preload_cli" regime \
    "$examples/paper_constant_mass.toml" --starts 20 --threads 1 --analysis-periods 2000 --no-plots \
    -o "$work/oom" >"$work/oom.out" 2>"$work/oom.err"
  rc=$?
  json=$work/oom/regime.json
  if [ "$rc" -ne 1 ]; then echo "regime out of memory: exit $rc, expected 1"; cat "$work/oom.err"; fail=1
  elif ! grep -q '"status_message": "out of memory' "$json"; then echo "regime out of memory: no reason in $json"; fail=1
  elif ! grep -q '"status": "stopped_early"' "$json"; then echo "regime out of memory: no status in $json"; fail=1
  else echo "regime out of memory: $(tail -1 "$work/oom.err")"
  fi
fi
exit $fail
