#!/usr/bin/env python3
"""Paired differences between two `intent goal eval` runs over the same concepts.

Usage: goal_eval_paired.py BEFORE/results.csv AFTER/results.csv [--method posterior]
           [--method-after posterior-types] [--metric roc_auc]

The runs must share seed, families and --concepts (the concepts and query sets
are then identical); one file twice compares two methods of one run. Prints,
per family and K (and "all", the families pooled, when there are several),
both means and medians, the mean paired difference AFTER - BEFORE and its 95%
bootstrap CI over concepts (paired_evd.bootstrap: 10,000 resamples, seed 0).
"""
import argparse
import csv
import statistics
from collections import defaultdict

from paired_evd import bootstrap


def read(path, method, metric):
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["method"] == method:
                out[(row["family"], int(row["shots"]), int(row["concept"]))] = float(row[metric])
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before")
    parser.add_argument("after")
    parser.add_argument("--method", default="posterior", help="BEFORE's method (and AFTER's, by default)")
    parser.add_argument("--method-after", help="AFTER's method")
    parser.add_argument("--metric", default="roc_auc", help="accuracy, roc_auc or roc_auc_hard")
    args = parser.parse_args()
    before = read(args.before, args.method, args.metric)
    after = read(args.after, args.method_after or args.method, args.metric)
    cells = defaultdict(list)
    families = {key[0] for key in before}
    for key in sorted(set(before) & set(after)):
        cells[key[:2]].append((before[key], after[key]))
        if len(families) > 1:  # "all": every family's concepts pooled
            cells[("all", key[1])].append((before[key], after[key]))
    if not cells:
        raise SystemExit("no concepts in common for these methods")
    print(f"| family | K | n | before mean | after mean | before median | after median | after - before [95% CI] |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for (family, shots), pairs in sorted(cells.items()):
        b, a = [p[0] for p in pairs], [p[1] for p in pairs]
        d = [y - x for x, y in pairs]
        lo, hi = bootstrap(d)
        print(f"| {family} | {shots} | {len(pairs)} | {statistics.fmean(b):.3f} | {statistics.fmean(a):.3f} | "
              f"{statistics.median(b):.3f} | {statistics.median(a):.3f} | {statistics.fmean(d):+.3f} [{lo:+.3f}, {hi:+.3f}] |")


if __name__ == "__main__":
    main()
