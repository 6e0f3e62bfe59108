#!/usr/bin/env python3
"""Writes the hand-made task set of docs/guide.md ("Your own tasks"): 5x5 rooms
where a robot goes to its charger or to its dock, avoids stairs and puddles, and
prefers floor or rug. No generator of intent wrote these: the rule below is the
whole of it. Deterministic (Python's random with a fixed seed).

    python3 examples/task-set/make_task_set.py [OUT_DIR]   # default: this folder
"""
import json
import os
import random
import sys

SIZE = 5
TERRAIN = ["floor", "rug"]
CHARGER, DOCK, STAIRS, PUDDLE = range(4)
SPLITS = [("train", 24), ("validation", 8), ("test", 16)]


def room(rng, task):
    """An intent.world: rug on about a third of the cells, then the charger,
    the dock, two stairs and a puddle on distinct random cells."""
    terrain = [[1 if rng.random() < 0.3 else 0 for _ in range(SIZE)] for _ in range(SIZE)]
    cells = rng.sample(range(SIZE * SIZE), 5)
    types = [CHARGER, DOCK, STAIRS, STAIRS, PUDDLE]
    objects = [{"row": c // SIZE, "col": c % SIZE, "type": t} for c, t in zip(cells, types)]
    return {"format": "intent.world", "version": 1, "family": "grid", "size": SIZE,
            "horizon": 2 * SIZE, "discount": 0.99, "terrain_types": TERRAIN, "object_types": 4,
            "terrain": terrain, "objects": objects, "task": task}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(out, exist_ok=True)
    rng = random.Random(2026)
    index = {"format": "intent.tasks", "version": 1, "tasks": []}
    for split, count in SPLITS:
        for i in range(count):
            goal = rng.choice([CHARGER, DOCK])
            rug_preferred = rng.random() < 0.5
            task = {"goal": goal, "obstacles": [STAIRS, PUDDLE], "preferred_terrain": 1 if rug_preferred else 0,
                    "terrain_reward": [-0.3, -0.1] if rug_preferred else [-0.1, -0.3],
                    "goal_reward": 1.0, "obstacle_reward": -5.0}
            name = "%s-%02d" % (split, i)
            for side in ("a", "b"):
                with open(os.path.join(out, "%s-%s.json" % (name, side)), "w") as f:
                    json.dump(room(rng, task), f, separators=(",", ":"))
                    f.write("\n")
            index["tasks"].append({"name": name, "split": split, "support": name + "-a.json",
                                   "query": name + "-b.json"})
    with open(os.path.join(out, "tasks.json"), "w") as f:
        json.dump(index, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
