#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""gnuplot's CPU time per figure and per terminal, for the figure scripts of a run folder.

Each <name>.gp that vibroimpact keeps (it keeps them when gnuplot is not on PATH, e.g.
`env PATH=/nonexistent build/release/vibroimpact simulate CASE -o DIR --quiet`) is cut at its
`set terminal` lines into the data blocks, the PNG part (pngcairo) and the SVG part. gnuplot
runs the data blocks alone, data + PNG and data + SVG, in DIR; the best CPU time (user + sys)
of RUNS runs is printed per part, with gnuplot's start alone.

Usage: gnuplot_share.py DIR [RUNS]
"""
import os
import resource
import subprocess
import sys


def cpu_ms(script, folder, runs):
    path = os.path.join(folder, ".gnuplot-share.gp")
    with open(path, "w", encoding="utf-8") as f:
        f.write(script)
    best = float("inf")
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(["gnuplot", path], cwd=folder, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       check=False)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        best = min(best, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    os.remove(path)
    return 1e3 * best


def main():
    folder = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    start = cpu_ms("a = 1\n", folder, runs)
    print(f"gnuplot start alone {start:6.1f} ms")
    total_png = total_svg = 0.0
    for name in sorted(n for n in os.listdir(folder) if n.endswith(".gp") and not n.startswith(".")):
        with open(os.path.join(folder, name), encoding="utf-8") as f:
            text = f.read()
        png_at, svg_at = text.find("set terminal pngcairo"), text.find("set terminal svg")
        if png_at < 0 or svg_at < png_at:
            print(f"{name}: not a PNG-then-SVG figure script, skipped")
            continue
        data, png, svg = text[:png_at], text[png_at:svg_at], text[svg_at:]
        data_ms = cpu_ms(data, folder, runs)
        png_ms = cpu_ms(data + png, folder, runs) - data_ms
        svg_ms = cpu_ms(data + svg, folder, runs) - data_ms
        total_png += png_ms
        total_svg += svg_ms
        print(f"{name[:-3]:22s} data {data_ms - start:6.1f}  png {png_ms:6.1f}  svg {svg_ms:6.1f} ms")
    print(f"{'all':22s} png {total_png:6.1f}  svg {total_svg:6.1f} ms")


if __name__ == "__main__":
    main()
