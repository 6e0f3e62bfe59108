"""The goal-classifier protocol from Python: the concept posterior against its ceiling on held-out concepts.

    PYTHONPATH=build/release/python python3 examples/python/goal_eval.py

8 held-out concepts of each relational family (near, offset), learned from K = 1 and 5 positives each and
scored on balanced query sets with hard negatives; `posterior-exact` is the same posterior on the
generator's own objects (a perfect detector), a ceiling. Prints the library's summary: ROC-AUC per family,
method and K with its interval over held-out object types, and the paired gap to the ceiling.
"""

import pathlib

import intent

ROOT = pathlib.Path(__file__).resolve().parents[2]

out = intent.goal_eval(
    posterior=str(ROOT / "data" / "goals" / "posterior.pt"),
    methods=["posterior-exact", "posterior"],
    families=["near", "offset"],
    shots=[1, 5],
    concepts=8,
)
for c in out["summary"]["cells"]:
    a = c["roc_auc"]
    print(f"{c['family']:6s} {c['method']:15s} K={c['shots']} ROC-AUC {a['mean']:.3f} [{a['lo']:.3f}, {a['hi']:.3f}]")
for p in out["summary"]["paired"]:
    d = p["roc_auc_difference"]
    print(f"{p['family']:6s} K={p['shots']} ceiling - posterior: {d['mean']:.3f} [{d['lo']:.3f}, {d['hi']:.3f}]")
