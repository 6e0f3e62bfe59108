"""MDPs from numpy and scipy agree with MDP files, and the solver's derivatives
agree with central differences and with a plain numpy soft value iteration."""

import numpy as np
import pytest
import scipy.sparse

import intent
from conftest import random_mdp, rollouts


def test_a_dense_array_mdp_gives_the_same_gradient_as_the_same_mdp_from_a_file(corridor, tmp_path):
    from_file, demos = corridor
    dense = intent.MDP(from_file.dense_transitions(), from_file.start, from_file.horizon, from_file.discount,
                       features=from_file.features)
    reward = np.random.default_rng(0).normal(size=from_file.n_states)
    loss_file, grad_file = intent.maxent_loss(from_file, demos, reward)
    loss_dense, grad_dense = intent.maxent_loss(dense, demos, reward)
    assert loss_dense == loss_file
    np.testing.assert_array_equal(grad_dense, grad_file)
    # And back through a file of its own.
    dense.save(str(tmp_path / "m.json"))
    _, grad_again = intent.maxent_loss(intent.MDP.load(str(tmp_path / "m.json")), demos, reward)
    np.testing.assert_array_equal(grad_again, grad_file)


def test_a_scipy_sparse_mdp_equals_the_dense_one():
    mdp, p = random_mdp(1)
    n_states, n_actions, _ = p.shape
    rows = np.concatenate([p[:, a, :] for a in range(n_actions)])  # row a*S + s
    sparse = intent.MDP(scipy.sparse.csr_matrix(rows), mdp.start, mdp.horizon, mdp.discount, features=mdp.features)
    np.testing.assert_array_equal(sparse.dense_transitions(), p)
    demos = rollouts(p, mdp.start, mdp.horizon, 4, seed=2)
    r = np.linspace(-1, 1, n_states)
    np.testing.assert_allclose(intent.maxent_loss(sparse, demos, r)[1], intent.maxent_loss(mdp, demos, r)[1], rtol=0,
                               atol=1e-14)


def test_sparse_row_entries_give_the_same_mdp_as_the_dense_array():
    mdp, p = random_mdp(11)
    s, a, nxt = np.nonzero(p)
    entries = np.stack([s, a, nxt, p[s, a, nxt]], axis=1)
    from_entries = intent.MDP(entries[::-1], mdp.start, mdp.horizon, mdp.discount)  # any order
    np.testing.assert_array_equal(from_entries.dense_transitions(), p)


def test_the_gradient_and_hvp_match_central_differences():
    mdp, p = random_mdp(3)
    demos = rollouts(p, mdp.start, mdp.horizon, 5, seed=4)
    rng = np.random.default_rng(5)
    r, v = rng.normal(size=mdp.n_states), rng.normal(size=mdp.n_states)
    _, grad = intent.maxent_loss(mdp, demos, r)
    h = 1e-6
    for s in range(mdp.n_states):
        e = np.zeros(mdp.n_states)
        e[s] = h
        numeric = (intent.maxent_loss(mdp, demos, r + e)[0] - intent.maxent_loss(mdp, demos, r - e)[0]) / (2 * h)
        assert abs(grad[s] - numeric) < 1e-7
    hv = intent.maxent_hvp(mdp, demos, r, v)
    numeric = (intent.maxent_loss(mdp, demos, r + h * v)[1] - intent.maxent_loss(mdp, demos, r - h * v)[1]) / (2 * h)
    np.testing.assert_allclose(hv, numeric, atol=1e-7)


def test_a_batch_of_rewards_gives_each_rewards_own_result():
    mdp, p = random_mdp(6)
    demos = rollouts(p, mdp.start, mdp.horizon, 3, seed=7)
    rewards = np.random.default_rng(8).normal(size=(4, mdp.n_states))
    losses, grads = intent.maxent_loss(mdp, demos, rewards)
    assert losses.shape == (4,) and grads.shape == (4, mdp.n_states)
    for b in range(4):
        loss, grad = intent.maxent_loss(mdp, demos, rewards[b])
        assert abs(losses[b] - loss) < 1e-12
        np.testing.assert_allclose(grads[b], grad, atol=1e-12)


def numpy_soft_value_iteration(p, reward, start, horizon, discount):
    """The reference: dense log-space soft VI and visitation, as one would write it in numpy."""
    v = np.zeros(p.shape[0])
    policies = []
    for _ in range(horizon):
        q = reward[:, None] + discount * p @ v  # [S, A]
        m = q.max(axis=1, keepdims=True)
        v = (m + np.log(np.exp(q - m).sum(axis=1, keepdims=True)))[:, 0]
        policies.append(np.exp(q - v[:, None]))
    d, mu = start.copy(), np.zeros(p.shape[0])
    for t, pi in enumerate(reversed(policies)):
        mu += discount**t * d
        d = np.einsum("s,sa,sat->t", d, pi, p)
    return mu, start @ v


@pytest.mark.parametrize("discount", [0.0, 0.9, 1.0])  # 0: a myopic expert
def test_the_solver_agrees_with_a_plain_numpy_soft_value_iteration(discount):
    mdp, p = random_mdp(9, n_states=12, n_actions=4, horizon=7, discount=discount)
    reward = np.random.default_rng(10).normal(size=mdp.n_states)
    solver = intent.Solver(mdp)
    solver.solve(reward)
    mu, log_z = numpy_soft_value_iteration(p, reward, mdp.start, mdp.horizon, mdp.discount)
    np.testing.assert_allclose(solver.visitation[0], mu, atol=1e-12)
    assert abs(solver.log_partition[0] - log_z) < 1e-12
    values = solver.values()
    assert values.shape == (1, mdp.horizon + 1, mdp.n_states)
    np.testing.assert_allclose(solver.policy(0, 0).sum(axis=0), 1.0, atol=1e-12)


def test_the_solver_releases_the_gil():
    import sys
    import threading

    world = intent.World.generate(size=48, seed=1)
    mdp = world.mdp()
    solver = intent.Solver(mdp, batch=8)
    rewards = np.random.default_rng(0).normal(size=(8, mdp.n_states))
    entering, solved = threading.Event(), threading.Event()

    def solve():
        entering.set()
        solver.solve(rewards)
        solved.set()

    # With no forced switches, a thread keeps the GIL until it blocks or releases it: the main thread can then
    # wake from its wait between `entering` and `solved` only if the solve itself releases the GIL. No timing.
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e6)
    try:
        worker = threading.Thread(target=solve)
        worker.start()
        entering.wait()
        ran_during_the_solve = not solved.is_set()
        worker.join()
    finally:
        sys.setswitchinterval(interval)
    assert ran_during_the_solve, "the main thread could not run while the solver worked: the GIL was held"


def test_state_action_rewards_agree_with_numpy_and_their_gradient_with_central_differences():
    mdp, p = random_mdp(11, n_states=7, n_actions=3, horizon=6)
    S, A = mdp.n_states, mdp.n_actions
    r = np.random.default_rng(12).normal(size=A * S)  # index a*S + s
    solver = intent.Solver(mdp, reward="state-action")
    solver.solve(r)
    # The reference: numpy soft VI with q = r(s, a) + gamma P v.
    v, policies = np.zeros(S), []
    for _ in range(mdp.horizon):
        q = r.reshape(A, S).T + mdp.discount * p @ v
        v = np.log(np.exp(q - q.max(axis=1, keepdims=True)).sum(axis=1)) + q.max(axis=1)
        policies.append(np.exp(q - v[:, None]))
    assert abs(solver.log_partition[0] - mdp.start @ v) < 1e-12
    d, mu = mdp.start.copy(), np.zeros((A, S))
    for t, pi in enumerate(reversed(policies)):
        mu += mdp.discount**t * (d[:, None] * pi).T
        d = np.einsum("s,sa,sat->t", d, pi, p)
    np.testing.assert_allclose(solver.visitation[0], mu.reshape(-1), atol=1e-12)
    demos = rollouts(p, mdp.start, mdp.horizon, 3, 13)
    loss, grad = intent.maxent_loss(mdp, demos, r, reward="state-action")
    h, numeric = 1e-6, np.zeros(A * S)
    for i in range(A * S):
        e = np.zeros(A * S)
        e[i] = h
        numeric[i] = (intent.maxent_loss(mdp, demos, r + e, reward="state-action")[0]
                      - intent.maxent_loss(mdp, demos, r - e, reward="state-action")[0]) / (2 * h)
    np.testing.assert_allclose(grad, numeric, atol=1e-7)
    tangent = np.random.default_rng(14).normal(size=A * S)
    hv = intent.maxent_hvp(mdp, demos, r, tangent, reward="state-action")
    fd = (intent.maxent_loss(mdp, demos, r + h * tangent, reward="state-action")[1]
          - intent.maxent_loss(mdp, demos, r - h * tangent, reward="state-action")[1]) / (2 * h)
    np.testing.assert_allclose(hv, fd, atol=1e-6)


def test_state_action_irl_says_which_action_the_demonstrator_preferred(corridor):
    mdp, demos = corridor  # every step but the last, the demonstrators move right (action 1), then stay
    fit = intent.maxent_irl(mdp, demos, reward="state-action")
    assert fit.reward.shape == (mdp.n_actions * mdp.n_states,) and fit.converged, fit.stop_reason
    solver = intent.Solver(mdp, reward="state-action")
    solver.solve(fit.reward)
    assert (solver.policy(0, 0)[1, :4] > 0.9).all()  # its soft-optimal policy moves right, as they did
    with pytest.raises(intent.IntentError, match="tabular"):
        intent.maxent_irl(mdp, demos, model="linear", reward="state-action")
