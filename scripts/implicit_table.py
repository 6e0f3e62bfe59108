#!/usr/bin/env python3
"""The table of scripts/eval-implicit-prior.sh's runs: mean EVD (median) / mean success per method and K.

    scripts/implicit_table.py OUT

OUT is the script's output folder (OUT/SETTING/{implicit,maml}/results.csv). Columns: the implicit prior
by MAP, the MAML prior by its gradient steps and by MAP under its implicit-step prior, the tied-linear MAP
(a rival tuned per K on the tuning tasks), linear MaxEnt, and the oracle-roles ceiling.
"""
import collections
import csv
import statistics
import sys

SETTINGS = [("optimal", "optimal"), ("soft-b1", "soft, β = 1"), ("soft-b3", "soft, β = 3"),
            ("slip01", "optimal, slip 0.1")]
COLUMNS = [("implicit", "mandril-map"), ("maml", "mandril"), ("maml", "mandril-map"), ("implicit", "tied-linear"),
           ("implicit", "linear"), ("implicit", "oracle-roles")]


def load(path):
    rows = collections.defaultdict(list)
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows[(r["method"], int(r["shots"]))].append((float(r["evd"]), float(r["success"])))
    return rows


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    print("| demonstrators | K | implicit, MAP | MAML, steps | MAML, MAP | tied-linear (rival) | linear | "
          "oracle-roles (ceiling) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for folder, label in SETTINGS:
        runs = {run: load(f"{root}/{folder}/{run}/results.csv") for run in ("implicit", "maml")}
        for k in sorted({k for (_, k) in runs["implicit"]}):
            cells = []
            for run, method in COLUMNS:
                values = runs[run].get((method, k))
                if not values:
                    cells.append("—")
                    continue
                evd, success = [e for e, _ in values], [s for _, s in values]
                cells.append(f"{statistics.fmean(evd):.3f} ({statistics.median(evd):.3f}) / "
                             f"{statistics.fmean(success):.3f}")
            print(f"| {label} | {k} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
