"""The meta-test protocol from Python: the typed grid prior against linear IRL on held-out object types.

    PYTHONPATH=build/release/python python3 examples/python/eval_irl.py

32 held-out tasks whose goal is an object type no training scene held, with counts that say nothing of
roles; K = 1 and 4 demonstrations. Prints mean and median EVD per method and K, and the paired
difference typed - linear with a bootstrap interval (numpy only).
"""

import pathlib

import numpy as np

import intent

ROOT = pathlib.Path(__file__).resolve().parents[2]

out = intent.eval_irl(
    prior=str(ROOT / "data" / "priors" / "grid8-typed.pt"),
    methods=["mandril", "linear"],
    setting="test-unseen",
    counts="random",
    shots=[1, 4],
    tasks=32,
)
rows = out["rows"]
method, shots, evd = np.array(rows["method"]), rows["shots"], rows["evd"]
print(f"{out['family']} {out['size']}x{out['size']}, test-unseen, 32 tasks")
for k in (1, 4):
    for m in ("mandril", "linear"):
        e = evd[(method == m) & (shots == k)]
        print(f"K={k} {m:8s} EVD mean {e.mean():.3f} median {np.median(e):.3f}")
    d = evd[(method == "mandril") & (shots == k)] - evd[(method == "linear") & (shots == k)]
    rng = np.random.default_rng(0)
    means = np.sort([rng.choice(d, d.size).mean() for _ in range(10000)])
    print(f"K={k} typed - linear: {d.mean():.3f} [{means[249]:.3f}, {means[9749]:.3f}]")
