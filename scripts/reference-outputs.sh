#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every example study (simulate, regime, identify, design, the paper map, a bifurcation
# sweep) without plots and writes a checksum list of their result files, with wall times and
# other run-dependent fields removed. Run it before and after a change that must not change
# results, then compare the two lists:
#   scripts/reference-outputs.sh build/release/vibroimpact /tmp/before
#   ... change, rebuild ...
#   scripts/reference-outputs.sh build/release/vibroimpact /tmp/after
#   diff /tmp/before/checksums.txt /tmp/after/checksums.txt
set -euo pipefail
BIN=$(realpath "${1:?usage: reference-outputs.sh VIBROIMPACT_BINARY OUT_DIR}")
OUT=${2:?usage: reference-outputs.sh VIBROIMPACT_BINARY OUT_DIR}
cd "$(dirname "$0")/.."
rm -rf "$OUT"; mkdir -p "$OUT"
for example in paper_constant_mass paper_linear_mass paper_piecewise_mass paper_energy_mass \
               paper_dual_spring paper_taylor_contact paper_design_machine; do
  "$BIN" simulate "examples/${example}.toml" -o "$OUT/simulate_${example}" --no-plots --quiet
done
"$BIN" regime examples/paper_dual_spring.toml -o "$OUT/regime_dual_spring" --no-plots --quiet
"$BIN" regime examples/paper_energy_mass.toml -o "$OUT/regime_energy_drift" --mass drift --no-plots --quiet
"$BIN" identify examples/paper_taylor_contact.toml --measured examples/measured_paper_motion.csv \
  --fit contact.alpha_10,contact.alpha_01 -o "$OUT/identify" --no-plots --quiet
"$BIN" design examples/paper_design.toml -o "$OUT/design" --no-plots --quiet
"$BIN" sweep examples/paper_dual_spring.toml --vary support.offset=20mm:45mm:64 \
  --vary "support.extra_stiffness=5280kN/m:158400kN/m:64" --starts 4 --max-transient 200 \
  --analysis-periods 24 --chaos-periods 0 --set solver.rtol=1e-7 --set solver.atol=1e-9 \
  -o "$OUT/map64" --no-plots --quiet
"$BIN" sweep examples/paper_dual_spring.toml --vary load.initial_mass=2500kg:5000kg:26 \
  --bifurcation -o "$OUT/mass_range" --no-plots --quiet
# Wall times, thread counts and the program version are not results.
( cd "$OUT"
  find . -type f \( -name '*.json' -o -name '*.csv' -o -name '*.toml' \) ! -name 'sweep.store' | sort |
  while read -r f; do
    sed -E 's/"(wall_time_s|elapsed_s|threads|version)": *[^,}]*/"\1": -/g' "$f" | sha256sum | sed "s|-\$|$f|"
  done > checksums.txt )
echo "$(wc -l < "$OUT/checksums.txt") result files: $OUT/checksums.txt"
