#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# Usage: compare_attractor_sets.py A/sweep.csv B/sweep.csv [N listed]
"""Compare the attractor sets of two sweep.csv files point by point.
An attractor is (regime, k, Fmax); two periodic ones are the same when k agrees and Fmax within 2 %; irregular or impact-free ones by class."""
import csv, sys
from collections import defaultdict

def load(path):
    pts = defaultdict(list)
    with open(path) as f:
        for r in csv.DictReader(f):
            pts[int(r['point'])].append(r)
    return pts

def same(a, b):
    if a['regime'] != b['regime'] or a['k'] != b['k']: return False
    if a['regime'] != 'periodic': return True  # irregular Fmax is a noisy sample: one per class
    fa, fb = float(a['max_impact_force_n']), float(b['max_impact_force_n'])
    if fa != fa or fb != fb: return True
    return abs(fa - fb) <= 0.02 * max(abs(fa), abs(fb), 1.0)

def label(a): return f"{a['regime']} k={a['k']} F={float(a['max_impact_force_n'])/1e3:.1f}kN"

A, B = load(sys.argv[1]), load(sys.argv[2])
lost = gained = 0; shadows = 0; lost_pts = []; gained_pts = []
dom_diff = 0
na = sum(len(v) for v in A.values()); nb = sum(len(v) for v in B.values())
for p in sorted(set(A) | set(B)):
    a, b = A.get(p, []), B.get(p, [])
    l = [x for x in a if not any(same(x, y) for y in b)]
    # A lost irregular attractor whose Fmax is within 0.1 % of one kept at the point: an
    # unsettled start of that orbit classified irregular in its short window, not a set.
    shadow = [x for x in l if x['regime'] != 'periodic' and any(
        abs(float(x['max_impact_force_n']) - float(y['max_impact_force_n'])) <= 1e-3 * float(y['max_impact_force_n'])
        for y in b)]

    shadows += len(shadow)
    g = [y for y in b if not any(same(x, y) for x in a)]
    lost += len(l); gained += len(g)
    if l: lost_pts.append((p, [label(x) for x in l]))
    if g: gained_pts.append((p, [label(y) for y in g]))
    da = max(a, key=lambda r: float(r['basin_share'])) if a else None
    db = max(b, key=lambda r: float(r['basin_share'])) if b else None
    if da and db and not same(da, db): dom_diff += 1
print(f"points {len(A)} / {len(B)}; attractors {na} / {nb}; only in first (lost): {lost} at {len(lost_pts)} points; only in second (gained): {gained} at {len(gained_pts)} points; dominant differs at {dom_diff} points; of the lost, {shadows} irregular with Fmax within 0.1 % of an attractor kept at the point")
for name, lst in (("lost", lost_pts), ("gained", gained_pts)):
    for p, labels in lst[:int(sys.argv[3]) if len(sys.argv) > 3 else 15]:
        print(f"  {name} point {p}: {', '.join(labels)}")
