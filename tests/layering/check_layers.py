#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Fails when a library folder includes a folder above it in the layer order.

The order is the table of docs/architecture.md ("Layers"): its rows, top to bottom, are the
layers from the bottom up, and a layer may include its own headers, those of the layers
listed before it, and vibroimpact/errors.hpp. Every folder under include/vibroimpact/ and
src/ must be in the table. Usage: check_layers.py SOURCE_DIR
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
table_row = re.compile(r"^\|\s*`([a-z_]+)/`\s*\|")
layers = [m.group(1) for line in (root / "docs/architecture.md").read_text().splitlines()
          if (m := table_row.match(line))]
if not layers:
    sys.exit("docs/architecture.md: no layer table (rows starting with | `folder/` |)")
rank = {name: i for i, name in enumerate(layers)}
include = re.compile(r'^\s*#\s*include\s+"vibroimpact/([a-z_]+)/', re.M)

problems = []
for base in (root / "include/vibroimpact", root / "src"):
    for path in sorted(base.rglob("*")):
        if path.suffix not in (".hpp", ".cpp", ".h") or path.parent == base:
            continue
        layer = path.relative_to(base).parts[0]
        where = path.relative_to(root)
        if layer not in rank:
            problems.append(f"{where}: folder '{layer}/' is not in the layer table of docs/architecture.md")
            continue
        text = path.read_text(errors="replace")
        for m in include.finditer(text):
            used = m.group(1)
            line = text.count("\n", 0, m.start()) + 1
            if used not in rank:
                problems.append(f"{where}:{line}: includes vibroimpact/{used}/, which is not a layer")
            elif rank[used] > rank[layer]:
                problems.append(f"{where}:{line}: layer '{layer}' includes '{used}', a layer above it")

for p in problems:
    print(p)
print(f"{len(layers)} layers ({' < '.join(layers)}); {len(problems)} include(s) against the order")
sys.exit(1 if problems else 0)
