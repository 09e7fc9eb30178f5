#!/usr/bin/env python3
"""Compare two trace.csv files column by column (names matched, order free).

Usage: compare_traces.py A.csv B.csv [--rtol 1e-6] [--atol 1e-9]
Prints the largest absolute and relative difference per column group and exits 1 when any value
differs beyond atol + rtol * |b|.
"""
import argparse
import csv
import sys


def load(path):
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--atol", type=float, default=1e-9)
    args = ap.parse_args()
    a, b = load(args.a), load(args.b)
    if len(a) != len(b):
        print(f"row counts differ: {len(a)} vs {len(b)}")
        return 1
    cols = [c for c in a[0] if c in b[0]]
    missing = sorted(set(a[0]) ^ set(b[0]))
    if missing:
        print("columns only in one file:", ", ".join(missing))
    worst = {}
    bad = 0
    for ra, rb in zip(a, b):
        for c in cols:
            x, y = float(ra[c]), float(rb[c])
            d = abs(x - y)
            group = c.rsplit("_", 1)[0] if c[-1].isdigit() else c
            if d > worst.get(group, (0.0, 0.0, None))[0]:
                worst[group] = (d, d / max(abs(y), 1e-300), ra["t"])
            if d > args.atol + args.rtol * abs(y):
                bad += 1
    for g, (d, r, t) in sorted(worst.items()):
        print(f"{g:>12}: max |diff| {d:.3e} (rel {r:.3e}) at t={t}")
    print(f"{len(a)} rows, {len(cols)} columns, {bad} values beyond tolerance")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
