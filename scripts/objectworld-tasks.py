#!/usr/bin/env python3
"""Builds an Objectworld task set (Levine, Popovic and Koltun 2011) as intent.mdp
files, from the benchmark's own rule written out here, not from intent's
generator: an N x N grid, five actions (stay and the four moves) that go where
intended with probability 0.7 and to one of the other four otherwise, objects
with an outer and an inner colour on random cells, and per-state features the
Euclidean distances to the nearest object of each outer and each inner colour
(Levine's continuous features; the inner colours are distractors). The reward
of a state is +1 within distance a of outer colour A and b of outer colour B,
-1 within a of A alone, 0 elsewhere; the benchmark's rule is A = 0, B = 1,
a = 3, b = 2.

Train tasks draw a rule variant (A, B ordered from the colours; (a, b) from
VARIANTS) and two random layouts, A's and B's; validation and test tasks use
the benchmark's rule on fresh layouts. Deterministic in --seed.

    python3 scripts/objectworld-tasks.py OUT_DIR [--size 16] [--objects 16] [--colours 2]
                                         [--train 256] [--validation 32] [--test 32] [--seed 0]

Then: intent meta-train --task-set OUT_DIR --model mlp ...; intent eval irl --task-set OUT_DIR ...
(scripts/objectworld-benchmark.sh runs both and writes data/benchmarks/objectworld/).
"""
import argparse
import json
import math
import os
import random

MOVES = [(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)]  # stay, up, down, left, right
BENCHMARK_RULE = (0, 1, 3.0, 2.0)
VARIANTS = [(3.0, 2.0), (2.0, 1.0), (4.0, 3.0), (3.0, 1.0), (2.0, 2.0), (4.0, 2.0)]


def transitions(n):
    rows = []
    for r in range(n):
        for c in range(n):
            s = r * n + c
            for a in range(len(MOVES)):
                probability = {}
                for b, (dr, dc) in enumerate(MOVES):
                    p = 0.7 if b == a else 0.3 / (len(MOVES) - 1)
                    rr, cc = r + dr, c + dc
                    t = rr * n + cc if 0 <= rr < n and 0 <= cc < n else s
                    probability[t] = probability.get(t, 0.0) + p
                rows += [[s, a, t, p] for t, p in sorted(probability.items())]
    return rows


def layout(rng, n, objects, colours):
    """Object cells with (outer, inner) colours; every outer colour present."""
    cells = rng.sample(range(n * n), objects)
    outer = [i % colours for i in range(objects)]
    return [(cell, outer[i], rng.randrange(colours)) for i, cell in enumerate(cells)]


def features(n, objects, colours):
    def nearest(cell, which, colour):
        r, c = divmod(cell, n)
        return min(math.hypot(r - o // n, c - o % n) for o, *colour_of in objects if colour_of[which] == colour)
    names = [f"distance to outer colour {k}" for k in range(colours)] + \
            [f"distance to inner colour {k}" for k in range(colours)]
    inner_present = [any(o[2] == k for o in objects) for k in range(colours)]
    rows = []
    for s in range(n * n):
        row = [nearest(s, 0, k) for k in range(colours)]
        row += [nearest(s, 1, k) if inner_present[k] else float(2 * n) for k in range(colours)]
        rows.append([round(v, 6) for v in row])
    return names, rows


def reward(rows, rule):
    a_colour, b_colour, a, b = rule
    return [1.0 if f[a_colour] <= a and f[b_colour] <= b else -1.0 if f[a_colour] <= a else 0.0 for f in rows]


def mdp(n, rng, args, rule, dynamics):
    names, rows = features(n, layout(rng, n, args.objects, args.colours), args.colours)
    return {"format": "intent.mdp", "version": 1, "n_states": n * n, "n_actions": len(MOVES),
            "transitions": dynamics, "start": [1.0 / (n * n)] * (n * n), "horizon": 2 * n, "discount": 0.9,
            "features": rows, "feature_names": names, "reward": reward(rows, rule),
            "action_names": ["stay", "up", "down", "left", "right"], "grid": [n, n]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out")
    parser.add_argument("--size", type=int, default=16)
    parser.add_argument("--objects", type=int, default=16)
    parser.add_argument("--colours", type=int, default=2)
    parser.add_argument("--train", type=int, default=256)
    parser.add_argument("--validation", type=int, default=32)
    parser.add_argument("--test", type=int, default=32)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    if not (4 <= args.size <= 64 and args.colours <= args.objects <= args.size ** 2 and args.colours >= 2):
        parser.error("expected 4 <= size <= 64 and 2 <= colours <= objects <= size^2")
    os.makedirs(args.out, exist_ok=True)
    rng = random.Random(args.seed)
    dynamics = transitions(args.size)
    index = {"format": "intent.tasks", "version": 1, "source": {"objectworld": vars(args)}, "tasks": []}
    for split, count in (("train", args.train), ("validation", args.validation), ("test", args.test)):
        for i in range(count):
            if split == "train":
                a_colour, b_colour = rng.sample(range(args.colours), 2)
                rule = (a_colour, b_colour) + rng.choice(VARIANTS)
            else:
                rule = BENCHMARK_RULE
            name = "%s-%03d" % (split, i)
            entry = {"name": name, "split": split, "rule": list(rule)}
            for side, key in (("a", "support"), ("b", "query")):
                path = os.path.join(args.out, "%s-%s.json" % (name, side))
                with open(path + ".tmp", "w") as f:
                    json.dump(mdp(args.size, rng, args, rule, dynamics), f, separators=(",", ":"))
                os.replace(path + ".tmp", path)
                entry[key] = os.path.basename(path)
            index["tasks"].append(entry)
    with open(os.path.join(args.out, "tasks.json.tmp"), "w") as f:
        json.dump(index, f, indent=1)
    os.replace(os.path.join(args.out, "tasks.json.tmp"), os.path.join(args.out, "tasks.json"))


if __name__ == "__main__":
    main()
