#!/usr/bin/env python3
"""Paired per-task EVD differences between two `intent eval irl` runs on the same tasks.

    scripts/paired_evd.py A/results.csv B/results.csv [--method-a mandril] [--method-b mandril]

Both runs must share the setting, seed and task count (their task j is the same task). For each K that
both hold, prints the mean of EVD_A - EVD_B over tasks, its 95% percentile bootstrap interval (10,000
resamples of the tasks, seed 0), the median and how many tasks A does better on. Used to compare two
priors (eval irl compares one prior with its baselines in one run).
"""
import argparse
import csv
import random
import statistics
import sys


def rows(path, method):
    out = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            if r["method"] == method:
                out[(int(r["shots"]), int(r["task"]))] = float(r["evd"])
    if not out:
        sys.exit(f"{path}: no rows of method '{method}'")
    return out


def bootstrap(d, resamples=10000, seed=0):
    rng = random.Random(seed)
    means = sorted(statistics.fmean(rng.choices(d, k=len(d))) for _ in range(resamples))
    return means[int(0.025 * resamples)], means[int(0.975 * resamples) - 1]


def paired_cells(d):
    """The cells of a paired row of differences `d` (negative: the first better): mean, CI, median, count."""
    lo, hi = bootstrap(d)
    better = sum(x < 0 for x in d)
    return f"{statistics.fmean(d):.3f} | [{lo:.3f}, {hi:.3f}] | {statistics.median(d):.3f} | {better} / {len(d)}"


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--method-a", default="mandril")
    p.add_argument("--method-b", default="mandril")
    args = p.parse_args()
    a, b = rows(args.a, args.method_a), rows(args.b, args.method_b)
    print("| K | mean A - B | 95% bootstrap CI | median | tasks A better |\n|---:|---:|---|---:|---:|")
    for k in sorted({k for k, _ in a} & {k for k, _ in b}):
        tasks = sorted(j for kk, j in a if kk == k and (k, j) in b)
        print(f"| {k} | {paired_cells([a[(k, j)] - b[(k, j)] for j in tasks])} |")


if __name__ == "__main__":
    main()
