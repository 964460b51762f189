#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Formats every C++ file of the tree in place with .clang-format (clang-format 14, Debian
# package clang-format). `scripts/format.sh --check` changes nothing and fails when a file
# is not formatted.
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format}
mapfile -t files < <(find include src tests bench examples -name '*.cpp' -o -name '*.hpp' | sort)
if [[ ${1:-} == --check ]]; then
  "$CLANG_FORMAT" --dry-run --Werror "${files[@]}"
else
  "$CLANG_FORMAT" -i "${files[@]}"
fi
echo "format.sh: ${#files[@]} files"
