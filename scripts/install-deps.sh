#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs every Debian package vibroimpact needs to build, test, benchmark and plot.
# The single list of dependencies: keep it in sync with CMakeLists.txt find_package calls.
#   scripts/install-deps.sh [all|build|run]
# build: what configuring and building the release and sanitize trees needs; run: what only
# the tests and the fuzz phase need (scripts/test.sh installs these while the release build
# compiles); all (default): both.
set -euo pipefail
BUILD_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  ccache                 # compiler cache: a second build on one machine recompiles only what changed
  libeigen3-dev          # dense linear algebra (identification covariance, shooting and Floquet multipliers, extrapolation)
  libceres-dev           # nonlinear least squares (identify)
  libtomlplusplus-dev    # case files
  libcli11-dev           # command line
  libfmt-dev             # formatting
  nlohmann-json3-dev     # summary.json / design.json
  libgtest-dev libgmock-dev googletest  # tests
  libbenchmark-dev       # benchmarks
  libopenmpi-dev openmpi-bin  # MPI: sweeps over the ranks of a cluster job (optional in CMake; tests label "mpi")
  python3 python3-numpy python3-scipy   # independent reference implementation in tests
  pybind11-dev python3-dev python3-pytest python3-pandas python3-matplotlib  # the Python module and its tests; pandas also: every CSV loads with pandas.read_csv
)
RUN_PACKAGES=(
  gnuplot-nox            # plots (pngcairo + svg terminals)
  clang libclang-rt-14-dev  # libFuzzer targets of the readers (scripts/fuzz.sh, preset fuzz)
  procps                 # pgrep: the MPI kill tests find the launcher's rank processes
  chromium               # test: report.html opened in a headless browser (ctest label "browser")
  octave                 # test: every CSV loads with MATLAB-language readers (textscan, importdata, dlmread, csvread)
)
case ${1:-all} in
  build) PACKAGES=("${BUILD_PACKAGES[@]}") ;;
  run) PACKAGES=("${RUN_PACKAGES[@]}") ;;
  all) PACKAGES=("${BUILD_PACKAGES[@]}" "${RUN_PACKAGES[@]}") ;;
  *) echo "usage: install-deps.sh [all|build|run]" >&2; exit 2 ;;
esac
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "vibroimpact: all dependencies present (${1:-all})"
