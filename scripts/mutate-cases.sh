#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Case-file mutation test: N (default 1000) mutants of the example case files (numbers scaled
# by powers of ten, signs flipped, units swapped, lines dropped or duplicated), each simulated
# with a time limit. A crash (signal), an internal error (exit 3) or a hang (past LIMIT s,
# default 20) fails the script; exit 0, 1 or 2 with a message are accepted outcomes.
#   scripts/mutate-cases.sh VIBROIMPACT_CLI [N] [LIMIT_S] [SEED]
# Environment: JOBS (mutants run at once, default: the number of cores).
set -uo pipefail
cli=${1:?usage: mutate-cases.sh VIBROIMPACT_CLI [N] [LIMIT_S] [SEED]}
count=${2:-1000} limit=${3:-20} seed=${4:-1}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$root/examples" "$work" "$count" "$seed" <<'PY'
import random, re, sys, pathlib
examples, work, count, seed = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
rng = random.Random(seed)
cases = [p for p in sorted(examples.glob("paper_*.toml")) if "design" not in p.name]
units = ["kg", "t", "m", "mm", "s", "ms", "Hz", "N", "kN", "N/m", "kN/m", "N*s/m", "m/s", "1"]
number = re.compile(r"-?\d+(\.\d+)?([eE][-+]?\d+)?")
def mutate_line(line):
    r = rng.random()
    m = list(number.finditer(line))
    if m and r < 0.6:
        x = rng.choice(m)
        v = float(x.group(0)) * rng.choice([10.0 ** rng.randint(-15, 15), -1.0, 0.0, 1.0 + rng.random()])
        return line[:x.start()] + repr(v) + line[x.end():]
    if r < 0.75:
        return re.sub(r'"([-\d.eE+]+) [^"]*"', lambda q: '"%s %s"' % (q.group(1), rng.choice(units)), line)
    if r < 0.85:
        return ""
    return line + "\n" + line
for i in range(count):
    src = rng.choice(cases)
    lines = src.read_text().split("\n")
    for _ in range(rng.randint(1, 3)):
        k = rng.randrange(len(lines))
        lines[k] = mutate_line(lines[k])
    # Keep runs short: the mutation test is about bounds, not long simulations.
    text = "\n".join(lines)
    text = re.sub(r'^duration = .*$', 'duration = "%s s"' % rng.choice(["0.3", "0.5", "1"]), text, count=1, flags=re.M)
    (work / ("mutant%04d.toml" % i)).write_text(text)
PY
# JOBS mutants at a time (default: one per core), each in its own output folder; the outcomes
# are then read in mutant order, so the report does not depend on JOBS.
run_one() {
  timeout -s KILL "$limit" "$cli" simulate "$1" --quiet --no-plots -o "${1%.toml}.out" >/dev/null 2>"$1.err"
  echo $? >"$1.rc"
  rm -rf "${1%.toml}.out"
}
export -f run_one
export cli limit
printf '%s\0' "$work"/mutant*.toml | xargs -0 -n 1 -P "${JOBS:-$(nproc)}" bash -c 'run_one "$1"' run_one
fail=0 hung=0 crashed=0 internal=0
declare -A outcome
for f in "$work"/mutant*.toml; do
  rc=$(cat "$f.rc")
  outcome[$rc]=$(( ${outcome[$rc]:-0} + 1 ))
  if [ "$rc" -eq 137 ]; then hung=$((hung + 1)); echo "HANG (> ${limit} s): $f"; cp "$f" "$work/../" 2>/dev/null; fail=1
  elif [ "$rc" -gt 128 ]; then crashed=$((crashed + 1)); echo "CRASH (signal $((rc - 128))): $f"; cat "$f.err"; fail=1
  elif [ "$rc" -eq 3 ]; then internal=$((internal + 1)); echo "INTERNAL ERROR: $f"; cat "$f.err"; fail=1
  fi
done
summary=""
for rc in "${!outcome[@]}"; do summary+=" exit $rc: ${outcome[$rc]};"; done
echo "mutate-cases: $count mutants;$summary $hung hung, $crashed crashed, $internal internal errors"
exit $fail
