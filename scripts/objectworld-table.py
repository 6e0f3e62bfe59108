#!/usr/bin/env python3
"""The Objectworld benchmark's table from eval irl's results.csv: mean and
median EVD per method and K, and the paired comparisons the benchmark asks
for across demonstration counts (MandRIL at K against a learner from scratch
at K' >= K, per test layout), with 95% bootstrap CIs (10,000 resamples,
seed 0).

    python3 scripts/objectworld-table.py RESULTS_CSV [--pairs mandril:4:scratch:64,...]
"""
import argparse
import csv
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from paired_evd import bootstrap  # noqa: E402  (the same resampling as every paired table here)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("results")
    parser.add_argument("--pairs", default="mandril:4:scratch:64,mandril:4:linear:64,mandril:1:scratch:64,"
                                             "mandril:4:scratch:16,mandril:4:linear:16,mandril:4:scratch:4")
    args = parser.parse_args()
    evd = {}
    with open(args.results) as f:
        for row in csv.DictReader(f):
            evd.setdefault((row["method"], int(row["shots"])), {})[int(row["task"])] = float(row["evd"])
    print("| method | K | EVD mean | EVD median | tasks |")
    print("|---|---:|---:|---:|---:|")
    for (method, k), per_task in sorted(evd.items()):
        v = list(per_task.values())
        print(f"| {method} | {k} | {statistics.fmean(v):.3f} | {statistics.median(v):.3f} | {len(v)} |")
    print()
    print("| EVD of | minus EVD of | mean | 95% bootstrap CI | median | tasks the first is better |")
    print("|---|---|---:|---|---:|---:|")
    for pair in args.pairs.split(","):
        m, k, b, kb = pair.split(":")
        first, second = evd.get((m, int(k))), evd.get((b, int(kb)))
        if not first or not second:
            continue
        d = [first[t] - second[t] for t in sorted(first) if t in second]
        lo, hi = bootstrap(d)
        better = sum(x < 0 for x in d)
        print(f"| {m} K={k} | {b} K={kb} | {statistics.fmean(d):.3f} | [{lo:.3f}, {hi:.3f}] | "
              f"{statistics.median(d):.3f} | {better} / {len(d)} |")


if __name__ == "__main__":
    main()
