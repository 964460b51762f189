#!/bin/sh
# SPDX-License-Identifier: MIT
# Two sweeps started at the same instant on one empty folder, TRIALS times: exactly one must
# run (exit 0), the other must be refused cleanly (exit 2, "another running study" or "already
# holds a study"), and the folder must hold one study: case.toml of the winner (the two
# studies differ in frame.mass), a complete store, no temporary files left.
# Usage: store_race.sh VIBROIMPACT_CLI CASE_FILE WORK_DIR [TRIALS]
set -u
cli=$1 case_file=$2 work=$3 trials=${4:-30}
rm -rf "$work" && mkdir -p "$work" || exit 1
fail=0
i=0
while [ "$i" -lt "$trials" ]; do
  i=$((i + 1))
  dir="$work/trial$i"
  for who in a b; do
    mass=15960; [ "$who" = b ] && mass=15961
    ( "$cli" sweep "$case_file" --set "frame.mass=$mass kg" --vary excitation.frequency=16Hz:16.5Hz:2 --starts 1 \
        --max-transient 30 --min-transient 5 --no-plots --quiet -o "$dir" >"$work/$who.out" 2>"$work/$who.err"
      echo $? >"$work/$who.rc" ) &
  done
  wait
  rc_a=$(cat "$work/a.rc") rc_b=$(cat "$work/b.rc")
  winner=""
  if [ "$rc_a" = 0 ] && [ "$rc_b" = 2 ]; then winner=15960 loser=b
  elif [ "$rc_b" = 0 ] && [ "$rc_a" = 2 ]; then winner=15961 loser=a
  else
    echo "trial $i: exit codes $rc_a and $rc_b (want one 0 and one 2)"; cat "$work/a.err" "$work/b.err"; fail=1; continue
  fi
  if ! grep -Eq "another running study|already holds a study" "$work/$loser.err"; then
    echo "trial $i: unclear refusal:"; cat "$work/$loser.err"; fail=1
  fi
  if ! grep -q "^mass = $winner " "$dir/case.toml" 2>/dev/null; then
    echo "trial $i: case.toml is not the winner's (frame.mass $winner)"; fail=1
  fi
  if ls "$dir" | grep -q "tmp"; then echo "trial $i: temporary files left: $(ls "$dir")"; fail=1; fi
  # The store is one complete study: a resume of the winner's command computes nothing new.
  if ! "$cli" sweep "$case_file" --set "frame.mass=$winner kg" --vary excitation.frequency=16Hz:16.5Hz:2 --starts 1 \
      --max-transient 30 --min-transient 5 --no-plots --quiet -o "$dir" --resume >"$work/r.out" 2>&1; then
    echo "trial $i: the winner's store does not resume:"; cat "$work/r.out"; fail=1
  elif ! grep -q "computed now: 0 units" "$work/r.out"; then
    echo "trial $i: the store was incomplete:"; cat "$work/r.out"; fail=1
  fi
done
[ "$fail" = 0 ] && echo "store race: $trials trials, exactly one study ran each time"
exit $fail
