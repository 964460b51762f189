#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Sets up a fresh Debian machine, builds vibroimpact and runs the paper's machine
# (constant, linear, piecewise-linear and energy mass laws; dual springs), with plots and
# HTML reports in out/. The figures in both formats: PNG for slides, SVG for print and the report.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release
cmake --build --preset release -j"$(nproc)" --target vibroimpact
BIN=build/release/vibroimpact
for example in paper_constant_mass paper_linear_mass paper_piecewise_mass paper_energy_mass paper_dual_spring; do
  echo "== ${example}"
  "$BIN" simulate "examples/${example}.toml" -o "out/${example}" --figures png,svg
done
"$BIN" plot --compare out/paper_constant_mass out/paper_linear_mass out/paper_energy_mass -o out/compare_mass_laws \
  --figures png,svg
echo "Results: out/*/report.html"
