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
from paired_evd import paired_cells  # noqa: E402  (the same resampling as every paired table here)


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
        print(f"| {m} K={k} | {b} K={kb} | {paired_cells([first[t] - second[t] for t in sorted(first) if t in second])} |")


if __name__ == "__main__":
    main()
