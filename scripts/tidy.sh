#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs clang-tidy (14, .clang-tidy) over the library and CLI sources, with the compile
# commands of a configured build (default build/release; CMAKE_EXPORT_COMPILE_COMMANDS is on
# in CMakeLists.txt). Report only: prints the findings and a count per check, exits 0.
# Usage: scripts/tidy.sh [BUILD_DIR] [FILE...]   (about 15 min for all of src/ on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_TIDY=${CLANG_TIDY:-clang-tidy}
build=${1:-build/release}
shift || true
if [[ ! -f $build/compile_commands.json ]]; then
  echo "tidy.sh: $build/compile_commands.json missing; configure first (cmake --preset release)" >&2
  exit 2
fi
if (($#)); then files=("$@"); else mapfile -t files < <(find src -name '*.cpp' | sort); fi
report=$(mktemp)
trap 'rm -f "$report"' EXIT
printf '%s\n' "${files[@]}" | xargs -P"$(nproc)" -n1 "$CLANG_TIDY" -p "$build" --quiet 2>/dev/null >"$report" || true
cat "$report"
echo "tidy.sh: ${#files[@]} files; findings per check:"
grep -o '\[[a-z0-9.-]*\]$' "$report" | sort | uniq -c | sort -rn || echo "  none"
