"""Infer a reward in a grid world from four demonstrations with the MandRIL
prior, then plan a collision-free path with it.

    PYTHONPATH=build/release/python python3 examples/python/plan.py
"""

import pathlib

import numpy as np

import intent

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    world = intent.World.generate(size=8, seed=3)
    demos = world.expert_demos(count=4, seed=1)
    prior = intent.RewardPrior.load(str(ROOT / "data/priors/grid8-implicit.pt"))
    reward = prior.adapt(world, demos).reward(world)
    result = intent.plan(world, reward, planner="bitstar", time=1.0)
    print(f"{result.planner}: solved {result.solved}, cost {result.cost:.2f}, {len(result.waypoints)} waypoints")
    print("path (x, y):", np.round(result.waypoints[:, :2], 2).tolist())
    # The world's own goal: the cell of the highest true reward, centre at (col + 0.5, row + 0.5).
    row, col = divmod(int(np.argmax(world.true_reward())), world.size)
    end = result.waypoints[-1, :2]
    print("ends in the true goal cell:", bool(col <= end[0] <= col + 1 and row <= end[1] <= row + 1))


if __name__ == "__main__":
    main()
