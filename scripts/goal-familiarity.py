#!/usr/bin/env python3
"""How often goal learn's familiarity check warns on supports of 5 pictures, for a goal prior of
tabletop scenes: held-out concepts' positives (10 supports per family: false alarms), and pictures from
elsewhere (20 supports each): uniform noise, scenes Gaussian-blurred (sigma 2 px) and scenes with their
colour channels permuted (as goal eval's noise, blurred and recoloured families make them).

    PYTHONPATH=build/release/python python3 scripts/goal-familiarity.py data/goals/posterior.pt
"""
import sys
import numpy as np
import scipy.ndimage
import intent

prior = intent.GoalClassifier.load(sys.argv[1])
rng = np.random.default_rng(0)
rows = []
def rate(name, supports):
    warned = sum(prior.familiarity(s)["warns"] for s in supports)
    rows.append((name, warned, len(supports)))

held_out = {}
for family in ("present", "zone", "near", "offset"):
    supports = []
    for k in range(10):
        scenes = intent.scenes(concept_family=family, split="test", positives=5, negatives=0, seed=100 + k)
        supports.append(np.stack([s.render() for s in scenes]))
    held_out[family] = supports
    rate(f"held-out {family} positives", supports)
rate("uniform noise", [rng.integers(0, 256, size=(5, 64, 64, 3), dtype=np.uint8) for _ in range(20)])
base = [s for f in held_out.values() for s in f][:20]
rate("blurred (sigma 2 px)", [np.stack([np.clip(scipy.ndimage.gaussian_filter(im.astype(float), (2, 2, 0)), 0, 255)
                                           .astype(np.uint8) for im in s]) for s in base])
perms = [(0, 2, 1), (1, 0, 2), (1, 2, 0), (2, 0, 1), (2, 1, 0)]
rate("recoloured (channels permuted)", [s[..., list(perms[i % 5])] for i, s in enumerate(base)])
print("| pictures | supports warned about |\n|---|---:|")
for name, w, n in rows:
    print(f"| {name} | {w} / {n} |")
