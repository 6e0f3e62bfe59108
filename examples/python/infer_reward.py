"""Infer a reward from demonstrations on an MDP built in numpy, and time the
solver against a plain dense numpy soft value iteration of the same MDP.

    PYTHONPATH=build/release/python python3 examples/python/infer_reward.py

The MDP: a 32 x 32 grid (1,024 states), 5 actions with 20% slip, horizon 64,
uniform starts, a goal in one corner and a band of mud across the middle; the
expert is the soft-optimal policy of the true reward (MaxEnt's own model of
the expert). MaxEnt IRL with a linear reward on (goal, mud) features recovers
the weights' signs, and the inferred reward's argmax lands on the goal.
"""

import time

import numpy as np

import intent

N, A, T, GAMMA = 32, 5, 64, 0.99
S = N * N
MOVES = [(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1)]


def grid_transitions(slip=0.2):
    """Dense P[s, a, s'] of an N x N grid: the intended move, else one of the other four."""
    p = np.zeros((S, A, S))
    for s in range(S):
        r, c = divmod(s, N)
        for a in range(A):
            for b, (dr, dc) in enumerate(MOVES):
                rr, cc = r + dr, c + dc
                nxt = rr * N + cc if 0 <= rr < N and 0 <= cc < N else s
                p[s, a, nxt] += 1 - slip if a == b else slip / (A - 1)
    return p


def numpy_soft_value_iteration(p, reward, start):
    """What one would write with numpy alone: dense log-space soft VI, then the visitation."""
    v = np.zeros(S)
    policies = []
    for _ in range(T):
        q = reward[:, None] + GAMMA * (p @ v)
        m = q.max(axis=1, keepdims=True)
        v = (m + np.log(np.exp(q - m).sum(axis=1, keepdims=True)))[:, 0]
        policies.append(np.exp(q - v[:, None]))
    d, mu = start.copy(), np.zeros(S)
    for t, pi in enumerate(reversed(policies)):
        mu += GAMMA**t * d
        d = np.einsum("s,sa,sat->t", d, pi, p)
    return mu


def main():
    p = grid_transitions()
    rows, cols = np.divmod(np.arange(S), N)
    goal = (rows >= N - 3) & (cols >= N - 3)
    mud = np.abs(rows - N // 2) <= 1
    features = np.stack([goal, mud], axis=1).astype(float)
    true_weights = np.array([2.0, -1.0])
    true_reward = features @ true_weights
    start = np.full(S, 1.0 / S)
    mdp = intent.MDP(p, start, T, GAMMA, features=features, reward=true_reward)

    # Soft-optimal expert trajectories of the true reward.
    solver = intent.Solver(mdp)
    solver.solve(true_reward)
    rng = np.random.default_rng(0)
    demos = []
    for _ in range(32):
        s = rng.choice(S, p=start)
        states, actions = [], []
        for t in range(T):
            a = rng.choice(A, p=solver.policy(0, t)[:, s] / solver.policy(0, t)[:, s].sum())
            states.append(int(s))
            actions.append(int(a))
            s = rng.choice(S, p=p[s, a])
        demos.append((states, actions))

    fit = intent.maxent_irl(mdp, demos, model="linear", l2=0.01)
    print(f"linear MaxEnt IRL from {len(demos)} demos: weights goal {fit.parameters[0]:+.2f}, mud "
          f"{fit.parameters[1]:+.2f} (true {true_weights[0]:+.2f}, {true_weights[1]:+.2f}); {fit.iterations} "
          f"iterations, {fit.stop_reason}")
    print(f"argmax of the inferred reward on the goal: {bool(goal[np.argmax(fit.reward)])}")

    # The same soft VI + visitation, intent's solver against dense numpy.
    reward = fit.reward
    t0 = time.perf_counter()
    repeats = 20
    for _ in range(repeats):
        solver.solve(reward)
    intent_ms = (time.perf_counter() - t0) / repeats * 1e3
    t0 = time.perf_counter()
    mu = numpy_soft_value_iteration(p, reward, start)
    numpy_ms = (time.perf_counter() - t0) * 1e3
    assert np.allclose(mu, solver.visitation[0], atol=1e-9)
    print(f"soft VI + visitation, {S} states, horizon {T}: intent {intent_ms:.2f} ms, "
          f"dense numpy {numpy_ms:.0f} ms ({numpy_ms / intent_ms:.0f}x); results agree to 1e-9")


if __name__ == "__main__":
    main()
