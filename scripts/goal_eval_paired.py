#!/usr/bin/env python3
"""Paired differences between two `intent goal eval` runs over the same concepts.

Usage: goal_eval_paired.py BEFORE/results.csv AFTER/results.csv [--method posterior] [--metric roc_auc]

The runs must share seed, families and --concepts (the concepts and query sets
are then identical). Prints, per family and K, both means and medians, the mean
paired difference AFTER - BEFORE and its 95% bootstrap CI over concepts
(seeded: the same numbers every run).
"""
import argparse
import csv
import random
import statistics
from collections import defaultdict


def read(path, method, metric):
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["method"] == method:
                out[(row["family"], int(row["shots"]), int(row["concept"]))] = float(row[metric])
    return out


def bootstrap_ci(diffs, draws=2000, seed=0):
    rng = random.Random(seed)
    means = sorted(statistics.fmean(rng.choices(diffs, k=len(diffs))) for _ in range(draws))
    return means[int(0.025 * draws)], means[int(0.975 * draws) - 1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--method", default="posterior")
    parser.add_argument("--metric", default="roc_auc", help="accuracy, roc_auc or roc_auc_hard")
    args = parser.parse_args()
    before, after = read(args.before, args.method, args.metric), read(args.after, args.method, args.metric)
    cells = defaultdict(list)
    for key in sorted(set(before) & set(after)):
        cells[key[:2]].append((before[key], after[key]))
    if not cells:
        raise SystemExit(f"no concepts in common for method {args.method}")
    print(f"| family | K | n | before mean | after mean | before median | after median | after - before [95% CI] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for (family, shots), pairs in sorted(cells.items()):
        b, a = [p[0] for p in pairs], [p[1] for p in pairs]
        d = [y - x for x, y in pairs]
        lo, hi = bootstrap_ci(d)
        print(f"| {family} | {shots} | {len(pairs)} | {statistics.fmean(b):.3f} | {statistics.fmean(a):.3f} | "
              f"{statistics.median(b):.3f} | {statistics.median(a):.3f} | {statistics.fmean(d):+.3f} [{lo:+.3f}, {hi:+.3f}] |")


if __name__ == "__main__":
    main()
