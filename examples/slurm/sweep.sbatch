#!/bin/bash
# SPDX-License-Identifier: MIT
# A design study of the dual-spring machine over a Slurm allocation: 8 load masses x 8 drive
# frequencies, each a 256 x 256 map of offset x extra stiffness (a sweep has one or two axes,
# so the outer two are a loop): 64 studies, 4.2 million attractor searches.
#
# One MPI rank per node, one thread per core inside each rank. Rank 0 hands out the points one
# at a time (dynamic load balancing: subharmonic and chaotic points cost 10-50 times a
# harmonic one) and is the one writer of each study's sweep.store, so OUT must be on a file
# system the first node can write; the other ranks only read the case file.
#
#   sbatch examples/slurm/sweep.sbatch
#
# Every study runs with --resume: after a time limit, a failed node or scancel, submit the
# same script again (any node count): finished studies are only re-read, an interrupted one
# continues where its store ends, the rest start. The result files equal those of one machine.
#
#SBATCH --job-name=vibroimpact-study
#SBATCH --nodes=64
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=12:00:00
#SBATCH --output=vibroimpact-study-%j.log
set -euo pipefail

CASE=${CASE:-examples/paper_dual_spring.toml}
OUT=${OUT:-out/dual_spring_study}
for mass_kg in 2500 2860 3210 3570 3930 4290 4640 5000; do
  for frequency_hz in 14 14.5 15 15.5 16 16.5 17 17.5; do
    # --kill-on-bad-exit: a failed rank ends the job step (the store keeps every finished
    # point) instead of leaving the others waiting. With OpenMPI's mpirun instead of srun:
    #   mpirun -n "$SLURM_NTASKS" --map-by ppr:1:node:PE="$SLURM_CPUS_PER_TASK" vibroimpact sweep ...
    srun --kill-on-bad-exit=1 vibroimpact sweep "$CASE" \
      --set "load.initial_mass=${mass_kg}kg" --set "excitation.frequency=${frequency_hz}Hz" \
      --vary support.offset=20mm:45mm:256 \
      --vary "support.extra_stiffness=5280kN/m:158400kN/m:256" \
      --starts 4 --max-transient 200 --chaos-periods 0 \
      --threads "$SLURM_CPUS_PER_TASK" --quiet --no-plots --resume \
      -o "$OUT/m${mass_kg}kg_f${frequency_hz}Hz"
  done
done
