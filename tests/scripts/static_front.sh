#!/bin/sh
# SPDX-License-Identifier: MIT
# The static front end (src/cli/launcher/hand_over.cpp):
#  - `vibroimpact` needs no shared library (no NEEDED entry in its dynamic section), which is
#    what its start-up time rests on (README "Speed of the whole command");
#  - without `vibroimpact-full` beside it, `identify` and a rank of an MPI launcher end with
#    exit 2 and a message naming the missing program, instead of running without it.
# Usage: static_front.sh VIBROIMPACT_CLI WORK_DIR
set -u
cli=$1 work=$2
rm -rf "$work" && mkdir -p "$work" || exit 1
failed=0
if readelf -d "$cli" | grep -q NEEDED; then
  echo "vibroimpact needs shared libraries:"; readelf -d "$cli" | grep NEEDED; failed=1
fi
cp "$cli" "$work/vibroimpact" || exit 1
expect_hand_over_refused() {  # $1 what, then the environment and command
  what=$1; shift
  env "$@" >"$work/out.txt" 2>"$work/err.txt"
  status=$?
  if [ $status -ne 2 ] || ! grep -q "cannot run $work/vibroimpact-full (No such file or directory): vibroimpact hands $what" "$work/err.txt"; then
    echo "$what without vibroimpact-full: exit $status, stderr:"; cat "$work/err.txt"; failed=1
  fi
}
expect_hand_over_refused identify "$work/vibroimpact" identify case.toml
expect_hand_over_refused "the runs under an MPI launcher" OMPI_COMM_WORLD_SIZE=2 "$work/vibroimpact" --version
[ $failed -eq 0 ] && echo "static front: no shared library; hand-over refused with a message when vibroimpact-full is missing"
exit $failed
