#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Strong scaling of the 64 x 64 paper map (the map64 study of scripts/reference-outputs.sh)
# under mpirun: 1, 2, 4 ranks (or those given), one thread per rank. Prints the wall time of
# each whole run, the load balance the sweep prints, and checks that every sweep.csv is the
# same. Usage: scripts/mpi-scaling.sh VIBROIMPACT_BINARY OUT_DIR [RANKS...]
# As root, mpirun needs OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (set here);
# more ranks than cores need --oversubscribe (given).
set -euo pipefail
BIN=$(realpath "${1:?usage: mpi-scaling.sh VIBROIMPACT_BINARY OUT_DIR [RANKS...]}")
OUT=${2:?usage: mpi-scaling.sh VIBROIMPACT_BINARY OUT_DIR [RANKS...]}
shift 2
RANKS=("$@"); ((${#RANKS[@]})) || RANKS=(1 2 4)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$(dirname "$0")/.."
mkdir -p "$OUT"
echo "cores: $(nproc); load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for n in "${RANKS[@]}"; do
  start=$(date +%s.%N)
  mpirun --oversubscribe --bind-to none -n "$n" "$BIN" sweep examples/paper_dual_spring.toml --vary support.offset=20mm:45mm:64 \
    --vary "support.extra_stiffness=5280kN/m:158400kN/m:64" --starts 4 --max-transient 200 \
    --analysis-periods 24 --chaos-periods 0 --set solver.rtol=1e-7 --set solver.atol=1e-9 \
    -o "$OUT/map64_n$n" --no-plots --quiet --threads 1 --overwrite > "$OUT/map64_n$n.txt"
  end=$(date +%s.%N)
  printf 'ranks %d: wall %.1f s\n' "$n" "$(echo "$end - $start" | bc)"
  sed -n '/load balance/,$p' "$OUT/map64_n$n.txt"
done
sha256sum "$OUT"/map64_n*/sweep.csv
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
