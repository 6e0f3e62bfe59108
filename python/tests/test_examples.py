"""The examples in examples/python run and say what they promise."""

import os
import subprocess
import sys

from conftest import SOURCE


def run(name):
    out = subprocess.run([sys.executable, str(SOURCE / "examples" / "python" / name)], check=True,
                         capture_output=True, text=True, env=dict(os.environ))
    return out.stdout


def test_infer_reward_finds_the_goal_and_reports_the_solver_against_numpy():
    out = run("infer_reward.py")
    assert "argmax of the inferred reward on the goal: True" in out, out
    assert "dense numpy" in out and "x);" in out, out


def test_learn_goal_and_plan_run():
    assert "AUC" in run("learn_goal.py")
    assert "solved True" in run("plan.py")


def test_eval_irl_shows_the_typed_prior_beating_linear_irl_on_unseen_types():
    out = run("eval_irl.py")
    for k in (1, 4):
        line = next(l for l in out.splitlines() if l.startswith(f"K={k} typed - linear"))
        hi = float(line.split("[")[1].split(",")[1].rstrip("]"))
        assert hi < 0, out  # the whole interval below 0: typed is better on these held-out types
