"""Every class of bad input raises ValueError naming what is wrong, as the CLI does."""

import os
import subprocess

import numpy as np
import pytest

import intent
from conftest import EXAMPLES, random_mdp


def raises(match, f, *args, **kwargs):
    with pytest.raises(ValueError, match=match):
        f(*args, **kwargs)


def test_bad_mdps_name_the_field():
    _, p = random_mdp(1)
    start = np.full(p.shape[0], 1.0 / p.shape[0])
    raises("transitions", intent.MDP, p[:, :, :3], start, 5)  # not (S, A, S)
    raises("transitions", intent.MDP, p * 0.5, start, 5)  # rows do not sum to 1
    raises("transitions", intent.MDP, np.array([[0, 0, 1.5, 1.0]]), start[:2], 5)  # s' not an integer
    raises("start", intent.MDP, p, start[:3], 5)
    raises("start", intent.MDP, p, start * 2, 5)  # not a distribution
    raises("horizon", intent.MDP, p, start, 0)
    raises("discount", intent.MDP, p, start, 5, discount=1.5)
    raises("features", intent.MDP, p, start, 5, features=np.zeros((2, 2)))
    raises("reward", intent.MDP, p, start, 5, reward=np.full(p.shape[0], np.nan))


def test_bad_files_name_the_file(tmp_path):
    raises("no-such.json", intent.MDP.load, str(tmp_path / "no-such.json"))
    (tmp_path / "bad.json").write_text('{"format": "intent.mdp", "version": 1}')
    raises("bad.json", intent.MDP.load, str(tmp_path / "bad.json"))
    raises("bad.json", intent.World.load, str(tmp_path / "bad.json"))
    raises("bad.json", intent.Demos.load, str(tmp_path / "bad.json"))


def test_bad_demos_rewards_and_models_are_refused(corridor):
    mdp, demos = corridor
    raises("demos", intent.maxent_loss, mdp, [([0, 9], [1, 1])], np.zeros(mdp.n_states))  # state out of range
    raises("demos", intent.maxent_loss, mdp, [], np.zeros(mdp.n_states))
    raises("rewards", intent.maxent_loss, mdp, demos, np.zeros(mdp.n_states + 1))
    raises("reward", intent.maxent_loss, mdp, demos, np.full(mdp.n_states, np.inf))
    raises("tangents", intent.maxent_hvp, mdp, demos, np.zeros(mdp.n_states), np.zeros((2, mdp.n_states)))
    raises("model", intent.maxent_irl, mdp, demos, model="deep")
    raises("hidden", intent.maxent_irl, mdp, demos, model="mlp", hidden=(8, 0))
    raises("l2", intent.maxent_irl, mdp, demos, l2=-1.0)
    raises("batch", intent.Solver, mdp, batch=0)
    solver = intent.Solver(mdp, batch=2)
    raises("rewards", solver.solve, np.zeros(mdp.n_states))  # one reward for a batch of two


def test_bad_plans_and_learned_model_input_are_refused(tmp_path):
    world = intent.World.load(str(EXAMPLES / "grid8-world.json"))
    raises("reward", intent.plan, world, np.zeros(5))
    raises("planner", intent.plan, world, world.true_reward(), planner="astar")
    raises("robot", intent.plan, world, world.true_reward(), robot="triangle")
    raises("no-such.pt", intent.RewardPrior.load, str(tmp_path / "no-such.pt"))
    (tmp_path / "junk.pt").write_bytes(b"not an archive")
    raises("junk.pt", intent.GoalClassifier.load, str(tmp_path / "junk.pt"))
    flo = intent.GoalClassifier.load(str(EXAMPLES.parent / "goals" / "flo.pt"))
    raises("images", flo.score, np.zeros((2, 64, 64), dtype=np.uint8))  # no colour channels
    raises("images", intent.GoalClassifier.learn, flo, [])


def test_limits_the_cli_enforces_hold_for_python_callers_too():
    _, p = random_mdp(1)
    start = np.full(p.shape[0], 1.0 / p.shape[0])
    mdp = intent.MDP(p, start, 5)
    # Once a segmentation fault: the thread count was unbounded in the library.
    raises("threads", intent.Solver, mdp, threads=100000)
    raises("threads", intent.Solver, mdp, threads=0)
    raises("batch", intent.Solver, mdp, batch=10**6)
    # Once a bare MemoryError from the solver: the horizon is bounded as in world files.
    raises("horizon", intent.MDP, p, start, 2**31 - 1)


def test_goal_images_are_uint8_or_floats_in_unit_range():
    prior = intent.GoalClassifier.load(str(EXAMPLES.parent / "goals" / "flo.pt"))  # its log-odds read every pixel
    rng = np.random.default_rng(1)
    as_uint8 = rng.integers(0, 256, size=(2, 64, 64, 3), dtype=np.uint8)
    # Floats in [0, 1] are the same pictures scaled (they were once cast to black images).
    np.testing.assert_array_equal(prior.log_odds(as_uint8.astype(np.float64) / 255.0), prior.log_odds(as_uint8))
    raises("images", prior.log_odds, as_uint8.astype(np.float64))  # 0..255 as floats: not in [0, 1]
    raises("images", prior.log_odds, np.full((1, 64, 64, 3), np.nan))
    raises("images", prior.log_odds, as_uint8.astype(np.int64))


def cli_error(*args):
    """What `intent` prints after "intent: error: " for these arguments (it must exit 2)."""
    out = subprocess.run([os.environ["INTENT_BINARY"], "-q", *args], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2, (args, out.returncode, out.stderr)
    return out.stderr.strip().removeprefix("intent: error: ")


def test_python_and_the_cli_say_the_same_of_the_same_bad_input(tmp_path, corridor):
    """The library names its parameter; Python shows the keyword passed, the CLI the flag typed."""
    mdp_path, demos_path = str(EXAMPLES / "corridor.mdp.json"), str(EXAMPLES / "corridor-demos.json")
    world_path = str(EXAMPLES / "grid8-world.json")
    world = intent.World.load(world_path)
    out = str(tmp_path / "out.json")
    cases = [  # (the Python call, its keyword, the same input to the CLI, its flag)
        (lambda: intent.maxent_irl(corridor[0], demos_path, l2=-1.0), "l2",
         ["infer", "--mdp", mdp_path, "--demos", demos_path, "--l2", "-1", "--out", out], "--l2"),
        (lambda: intent.maxent_irl(corridor[0], demos_path, steps=-1), "steps",
         ["infer", "--mdp", mdp_path, "--demos", demos_path, "--steps", "-1", "--out", out], "--steps"),
        (lambda: intent.maxent_irl(corridor[0], demos_path, validation=demos_path, patience=0), "patience",
         ["infer", "--mdp", mdp_path, "--demos", demos_path, "--validation-demos", demos_path, "--patience", "0",
          "--out", out], "--patience"),
        (lambda: intent.World.generate(size=1), "size", ["world", "--size", "1", "--out", out], "--size"),
        (lambda: intent.plan(world, world.true_reward(), goal=(100.0, 100.0)), "goal",
         ["plan", "--world", world_path, "--true-reward", "--goal", "100,100", "--out", out], "--goal"),
    ]
    for call, keyword, argv, flag in cases:
        with pytest.raises(intent.IntentError) as raised:
            call()
        e = raised.value
        assert (e.file, e.field) == ("", keyword), (keyword, e.file, e.field)
        assert str(e) == f"field '{keyword}': {e.message}"
        assert cli_error(*argv) == f"field '{flag}': {e.message}", argv


def test_errors_from_files_carry_the_file_and_field(tmp_path):
    (tmp_path / "bad.json").write_text('{"format": "intent.mdp", "version": 1}')
    with pytest.raises(intent.IntentError) as raised:
        intent.MDP.load(str(tmp_path / "bad.json"))
    assert raised.value.file == str(tmp_path / "bad.json") and raised.value.message
    assert str(raised.value).startswith(str(tmp_path / "bad.json") + ": ")


def test_a_solver_used_out_of_order_raises_an_intent_error():
    mdp, _ = random_mdp(2)
    with pytest.raises(intent.IntentError, match="solve first") as raised:
        intent.Solver(mdp).hvp(np.zeros(mdp.n_states))  # no solve yet: a bare RuntimeError once
    assert raised.value.field == "tangents"
    # Before any solve the solver holds no solution: reading one is refused (the policy was all ones once).
    for read in (lambda s: s.policy(0, 0), lambda s: s.values(), lambda s: s.visitation(), lambda s: s.log_partition()):
        with pytest.raises(intent.IntentError, match="solve first") as raised:
            read(intent.Solver(mdp))
        assert raised.value.field == "solve"
