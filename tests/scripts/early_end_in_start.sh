#!/bin/sh
# SPDX-License-Identifier: MIT
# An early end inside one long start, and design out of memory:
#  - `regime` and `design` get SIGINT while ONE start runs a transient of 10^6 periods (tens
#    of seconds alone; min = max transient, so it cannot settle earlier). The stop must reach
#    into the start: the command ends within BOUND_S seconds of the signal (polled every 0.1 s;
#    the start itself would take far longer), exit 1, the partial files written with the
#    status "stopped_early" and a reason naming the start. Before, the stop was read only
#    between starts: the command ran on to the end of the start.
#  - `design` runs out of memory (FAIL_ALLOC_LIB, tests/support/fail_alloc.cpp: the N-th
#    allocation of at least some size fails, as on an exhausted machine) in its third
#    envelope point, and in the shake-out load run after the envelope check: exit 1,
#    a message on stderr, design.json written with the finished points, "stopped_early", the
#    reason and the verdict INCOMPLETE. Before: "internal error: std::bad_alloc", exit 3, no
#    output folder (the load run was not guarded).
# Usage: early_end_in_start.sh VIBROIMPACT_CLI EXAMPLES_DIR WORK_DIR [FAIL_ALLOC_LIB DYNAMIC_CLI]
# (DYNAMIC_CLI: the same commands dynamically linked, for the LD_PRELOAD runs)
set -u
cli=$1 examples=$2 work=$3 fail_alloc=${4:-} preload_cli=${5:-$1}
bound_s=${BOUND_S:-2}
rm -rf "$work" && mkdir -p "$work" || exit 1
fail=0

# $1 name, $2 json file, then the command. SIGINT 1 s after the start; the command must end
# within bound_s, exit 1, and write the json with the status and a reason naming the start.
interrupt_in_start() {
  name=$1 json=$2
  shift 2
  # A background job of a script starts with SIGINT ignored: give it the default, as a terminal would.
  env --default-signal=INT "$@" >"$work/$name.out" 2>"$work/$name.err" &
  pid=$!
  sleep 1
  if ! kill -INT "$pid" 2>/dev/null; then
    echo "$name: ended before the interrupt"; cat "$work/$name.err"; fail=1; return
  fi
  polls=0 limit=$((bound_s * 10))
  while kill -0 "$pid" 2>/dev/null && [ "$polls" -lt "$limit" ]; do
    sleep 0.1
    polls=$((polls + 1))
  done
  if kill -0 "$pid" 2>/dev/null; then
    echo "$name: still running ${bound_s} s after SIGINT: the stop did not reach into the start"
    kill -KILL "$pid"; wait "$pid"; fail=1; return
  fi
  wait "$pid"
  rc=$?
  if [ "$rc" -ne 1 ]; then echo "$name: exit $rc, expected 1"; cat "$work/$name.err"; fail=1; return; fi
  if [ ! -s "$json" ]; then echo "$name: $json not written"; fail=1; return; fi
  grep -q '"status": "stopped_early"' "$json" || { echo "$name: no stopped_early status in $json"; fail=1; return; }
  grep -q '"status_message": "interrupted in start 1 (cancelled during the transient' "$json" ||
    { echo "$name: the reason does not name the start"; grep status_message "$json"; fail=1; return; }
  grep -q "partial results written" "$work/$name.err" || { echo "$name: no message on stderr"; fail=1; return; }
  echo "$name: ended $((polls * 100)) ms (polled) after SIGINT inside start 1, partial results written"
}

long="--min-transient 1000000 --max-transient 1000000"
# shellcheck disable=SC2086
interrupt_in_start regime "$work/regime/regime.json" "$cli" regime "$examples/paper_constant_mass.toml" --starts 1 \
  --threads 1 --continuation-step 0 $long --no-plots -q -o "$work/regime"

# A design spec of one envelope point and one start, whose transient is as long.
cat >"$work/long_start.toml" <<EOF
case = "$examples/paper_design_machine.toml"
[envelope]
mass_points = 1
frequency_points = 1
[envelope.starts]
zero = true
static_equilibrium = false
random = 0
continuation_step = 0
[regime]
min_transient_periods = 1000000
max_transient_periods = 1000000
EOF
interrupt_in_start design "$work/design/design.json" "$cli" design "$work/long_start.toml" --no-recommend \
  --threads 1 --no-plots -q -o "$work/design"
if [ -s "$work/design/design.json" ]; then
  grep -q '"INCOMPLETE' "$work/design/design.json" || { echo "design: verdict not INCOMPLETE"; fail=1; }
fi

# simulate interrupted long before its planned steady window (the last 20 % of 2000 s): the
# amplitudes of the window of what ran are unknown (null), not 0 mm (the behaviour before).
env --default-signal=INT "$cli" simulate "$examples/paper_constant_mass.toml" --set duration=2000 --no-plots -q \
  -o "$work/simulate" >"$work/simulate.out" 2>"$work/simulate.err" &
pid=$!
sleep 1
kill -INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
summary=$work/simulate/summary.json
if [ "$rc" -ne 1 ]; then echo "simulate: exit $rc, expected 1"; fail=1
elif grep -q '"frame_amplitude_m": 0\.0' "$summary" || ! grep -q 'before the planned steady window' "$summary"; then
  echo "simulate: an early end reports a steady amplitude, not unknown"; fail=1
else echo "simulate: interrupted early, steady amplitudes unknown (null)"
fi

if [ -n "$fail_alloc" ]; then
  # Three envelope points, two starts and two continuation starts each, steady windows of 2000
  # periods.
  cat >"$work/oom.toml" <<EOF
case = "$examples/paper_design_machine.toml"
[envelope]
mass_points = 3
frequency_points = 1
[envelope.starts]
zero = true
static_equilibrium = true
random = 0
[regime]
analysis_periods = 2000
EOF
  # $1 name, $2 size, $3 the failing allocation of that size (FAIL_ALLOC_NTH), $4 the expected
  # reason's start, then options.
  design_oom() {
    name=$1 bytes=$2 nth=$3 reason=$4
    shift 4
    FAIL_ALLOC_ABOVE_BYTES=$bytes FAIL_ALLOC_NTH=$nth LD_PRELOAD=$fail_alloc "$preload_cli" design "$work/oom.toml" \
      --no-recommend --threads 1 --no-plots -q -o "$work/$name" "$@" >"$work/$name.out" 2>"$work/$name.err"
    rc=$?
    json=$work/$name/design.json
    if [ "$rc" -ne 1 ]; then echo "$name: exit $rc, expected 1"; cat "$work/$name.err"; fail=1; return; fi
    if [ ! -s "$json" ]; then echo "$name: $json not written"; cat "$work/$name.err"; fail=1; return; fi
    grep -q '"status": "stopped_early"' "$json" || { echo "$name: no stopped_early status"; fail=1; return; }
    grep -q "\"status_message\": \"$reason" "$json" ||
      { echo "$name: reason not '$reason'"; grep status_message "$json"; fail=1; return; }
    grep -q '"INCOMPLETE' "$json" || { echo "$name: verdict not INCOMPLETE"; fail=1; return; }
    grep -q "partial results written" "$work/$name.err" || { echo "$name: no message on stderr"; fail=1; return; }
    echo "$name: $(grep -m1 -oE '"points_checked": [0-9]+' "$json") of 3, $(tail -1 "$work/$name.err")"
  }
  # The 30th allocation of 100 kB or more falls in the third point (of about 13 per point:
  # the allocation pattern of this build; if it moves, the message below says so).
  design_oom design_oom_envelope 100000 "${FAIL_NTH_ENVELOPE:-30}" "out of memory (std::bad_alloc) in " --no-startup
  # points_checked must show the finished points kept: at least one, fewer than three.
  checked=$(grep -m1 -oE '"points_checked": [0-9]+' "$work/design_oom_envelope/design.json" 2>/dev/null | grep -o '[0-9]*$')
  if [ "${checked:-0}" -lt 1 ] || [ "${checked:-0}" -ge 3 ]; then
    echo "design_oom_envelope: ${checked:-no} points checked, expected 1 or 2 (FAIL_NTH_ENVELOPE to move the failure)"
    fail=1
  fi
  # The load run's series columns (120 s at 64 samples a period: 0.98 MB each) are the only
  # allocations of 0.9 MB or more: the first fails.
  design_oom design_oom_loads 900000 1 "out of memory (std::bad_alloc) in the shake-out load run" --no-startup
fi
exit $fail
