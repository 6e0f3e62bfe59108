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


def test_a_goal_learned_from_five_positives_separates_held_out_scenes_and_the_plan_reaches_the_goal():
    out = run("learn_goal.py")
    auc = float(out.split("AUC ")[1].split()[0])
    assert auc > 0.9, out  # a zone concept from 5 positives: the posterior's test AUC is 0.96 (data/goals/README.md)
    out = run("plan.py")
    assert "solved True" in out and "ends in the true goal cell: True" in out, out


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


def test_a_prior_meta_trained_on_the_hand_written_task_set_beats_linear_irl_from_one_demonstration():
    out = run("task_set.py")
    assert "48 tasks of 5x5 grid worlds" in out and "meta-training 300/300" in out, out
    line = next(l for l in out.splitlines() if l.startswith("K=1 mandril - linear"))
    assert float(line.split("[")[1].split(",")[1].rstrip("]")) < 0, out
