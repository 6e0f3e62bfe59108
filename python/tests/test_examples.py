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


def test_goal_eval_separates_relational_concepts_and_reports_the_gap_to_its_ceiling():
    out = run("goal_eval.py")
    aucs = [float(l.split("ROC-AUC ")[1].split(" ")[0]) for l in out.splitlines() if "posterior " in l and "K=5" in l]
    assert len(aucs) == 3 and min(aucs) > 0.8, out  # near, offset, all: relational goals well above chance at K = 5
    gaps = [l for l in out.splitlines() if "ceiling - posterior" in l]
    assert len(gaps) == 6, out  # (near, offset, all) x K
