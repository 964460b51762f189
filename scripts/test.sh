#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Sets up a fresh Debian machine, builds vibroimpact and runs every test: what CI (.ci/run)
# does. Two builds:
#  1. release (-O3) with warnings as errors: every test, the examples, the consumer project;
#  2. sanitize (ASan + UBSan, -O1, halt on the first finding), warnings as errors: the test
#     suite again, without the shipped example runs (label "example", see README "Habits").
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
jobs=$(nproc)

cmake --preset release -DVIBROIMPACT_WERROR=ON
cmake --build --preset release -j"$jobs"
ctest --preset release

cmake --preset sanitize -DVIBROIMPACT_WERROR=ON
cmake --build --preset sanitize -j"$jobs"
ctest --preset sanitize
