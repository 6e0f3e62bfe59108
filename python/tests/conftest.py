"""Shared fixtures: the repository's shipped examples and a small random MDP."""

import os
import pathlib

import numpy as np
import pytest

import intent

SOURCE = pathlib.Path(os.environ.get("INTENT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXAMPLES = SOURCE / "data" / "examples"


@pytest.fixture
def corridor():
    """The shipped corridor MDP (5 states, the charger at 4) and its demonstrations."""
    return intent.MDP.load(str(EXAMPLES / "corridor.mdp.json")), str(EXAMPLES / "corridor-demos.json")


def random_mdp(seed, n_states=6, n_actions=3, horizon=5, discount=0.9, features=2):
    """A dense random MDP: every (s, a) reaches 3 random successors."""
    rng = np.random.default_rng(seed)
    p = np.zeros((n_states, n_actions, n_states))
    for s in range(n_states):
        for a in range(n_actions):
            nxt = rng.choice(n_states, size=3, replace=False)
            p[s, a, nxt] = rng.dirichlet(np.ones(3))
    start = rng.dirichlet(np.ones(n_states))
    phi = rng.normal(size=(n_states, features))
    return intent.MDP(p, start, horizon, discount, features=phi), p


def rollouts(mdp_dense, start, horizon, count, seed):
    """`count` uniformly random trajectories of the dense MDP, as (states, actions) pairs."""
    rng = np.random.default_rng(seed)
    n_states, n_actions, _ = mdp_dense.shape
    out = []
    for _ in range(count):
        s = rng.choice(n_states, p=start)
        states, actions = [], []
        for _ in range(horizon):
            a = int(rng.integers(n_actions))
            states.append(int(s))
            actions.append(a)
            s = rng.choice(n_states, p=mdp_dense[s, a])
        out.append((states, actions))
    return out
