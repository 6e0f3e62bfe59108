#!/usr/bin/env python3
"""Compares two `intent eval irl` results.csv files of the same protocol, cell by cell (method, K):
which cells are bit-identical, and how far each other cell's mean EVD and success moved, measured in
the first table's 95% half-widths (Student t over its tasks). What a change that should only round
differently is checked with: a shift well inside the half-width is noise the table already states.

    scripts/compare_eval_tables.py BEFORE/results.csv AFTER/results.csv
"""
import collections
import csv
import math
import sys
from statistics import mean, stdev

# Two-sided 95% Student t quantiles by degrees of freedom (the tables have 32 tasks: 31).
T975 = {7: 2.3646, 15: 2.1314, 31: 2.0395, 63: 1.9983}


def load(path):
    cells = collections.defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            cells[(row["method"], int(row["shots"]))].append(row)
    return cells


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = load(sys.argv[1]), load(sys.argv[2])
    if sorted(before) != sorted(after):
        sys.exit("the tables hold different (method, K) cells")
    identical, worst = 0, 0.0
    print("| method | K | metric | before | after | shift | shift / 95% half-width |\n|---|---:|---|---:|---:|---:|---:|")
    for key in sorted(before):
        if before[key] == after[key]:
            identical += 1
            continue
        for metric in ("evd", "success"):
            x = [float(r[metric]) for r in before[key]]
            y = [float(r[metric]) for r in after[key]]
            if x == y:
                continue
            half = T975.get(len(x) - 1, 1.96) * stdev(x) / math.sqrt(len(x))
            shift = mean(y) - mean(x)
            ratio = abs(shift) / half if half > 0 else math.inf
            worst = max(worst, ratio)
            print(f"| {key[0]} | {key[1]} | {metric} | {mean(x):.3f} | {mean(y):.3f} | {shift:+.3f} | {ratio:.2f} |")
    print(f"\n{identical} of {len(before)} cells bit-identical; largest shift {worst:.2f} half-widths")


if __name__ == "__main__":
    main()
