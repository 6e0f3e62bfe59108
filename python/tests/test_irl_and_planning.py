"""MaxEnt IRL from Python recovers known rewards; plans are collision-free paths to the goal."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import intent
from conftest import EXAMPLES


def test_linear_irl_puts_the_highest_reward_on_the_corridor_charger(corridor):
    mdp, demos = corridor
    fit = intent.maxent_irl(mdp, demos, model="linear")
    assert fit.converged, fit.stop_reason
    assert int(np.argmax(fit.reward)) == 4  # the charger, where every demonstration ends
    assert fit.parameters.shape == (mdp.features.shape[1],)


def test_every_model_recovers_the_goal_of_a_grid_world_from_expert_demos():
    for seed in (1, 2, 3):
        world = intent.World.generate(size=8, seed=seed)
        mdp = world.mdp()
        goal_cells = set(np.flatnonzero(mdp.reward == mdp.reward.max()))
        demos = world.expert_demos(count=16, seed=seed)
        for model in ("tabular", "linear", "mlp"):
            fit = intent.maxent_irl(mdp, demos, model=model, hidden=(16, 16))
            assert int(np.argmax(fit.reward)) in goal_cells, (seed, model)


def test_validation_demos_stop_the_fit_at_its_best_held_out_loss():
    world = intent.World.generate(size=8, seed=4)
    mdp = world.mdp()
    fit = intent.maxent_irl(mdp, world.expert_demos(4, seed=1), model="mlp", hidden=(16, 16), l2=1e-4,
                            validation=world.expert_demos(4, seed=2), patience=5)
    curve = np.array(fit.validation_curve)
    assert fit.best_iteration == int(np.argmin(curve))
    assert fit.iterations <= fit.best_iteration + 5


def test_a_plan_reaches_the_goal_along_a_path_of_waypoints():
    world = intent.World.generate(size=8, seed=5)
    reward = world.true_reward()
    result = intent.plan(world, reward, planner="bitstar", iterations=2000, time=30.0)
    assert result.solved, result.message
    assert result.waypoints.ndim == 2 and result.waypoints.shape[1] == 3
    goal = np.argmax(reward)
    centre = np.array([goal % world.size + 0.5, goal // world.size + 0.5])
    assert np.linalg.norm(result.waypoints[-1, :2] - centre) <= 0.25 + 1e-9


def test_a_linear_reward_from_one_world_applies_to_another_as_the_cli_applies_it(tmp_path):
    binary = os.environ["INTENT_BINARY"]
    a, b, d, ra, rb = (str(tmp_path / f) for f in ("a.json", "b.json", "d.json", "ra.json", "rb.json"))
    for argv in (["world", "--size", "8", "--seed", "3", "--out", a], ["world", "--rearrange", a, "--seed", "4", "--out", b],
                 ["demos", "--world", a, "--count", "4", "--out", d],
                 ["infer", "--world", a, "--demos", d, "--model", "linear", "--out", ra],
                 ["infer", "--world", b, "--model", ra, "--out", rb]):
        subprocess.run([binary, "-q", *argv], check=True, timeout=120)
    world_b = intent.World.load(b)
    on_b = intent.apply_reward(ra, world_b.mdp())
    np.testing.assert_allclose(on_b, json.loads(pathlib.Path(rb).read_text())["values"], rtol=1e-12, atol=1e-12)
    weights = json.loads(pathlib.Path(ra).read_text())["weights"]
    np.testing.assert_allclose(on_b, world_b.mdp().features @ weights, rtol=1e-12, atol=1e-12)
    subprocess.run([binary, "-q", "infer", "--world", a, "--demos", d, "--out", str(tmp_path / "t.json")], check=True)
    with pytest.raises(intent.IntentError, match="tabular") as raised:  # values of A's cells: nothing to apply
        intent.apply_reward(str(tmp_path / "t.json"), world_b.mdp())
    assert raised.value.file == str(tmp_path / "t.json") and raised.value.field == "model"


def test_reward_sd_is_the_clis_posterior_and_risk_aversion_keeps_the_goal(tmp_path, corridor):
    mdp, demos = corridor
    out = tmp_path / "r.json"
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "infer", "--mdp", str(EXAMPLES / "corridor.mdp.json"), "--demos",
                    demos, "--model", "linear", "--uncertainty", "--out", str(out)], check=True, timeout=120)
    cli = json.loads(out.read_text())
    fit = intent.maxent_irl(mdp, demos, model="linear")
    sd = intent.reward_sd(mdp, demos, fit.reward, model="linear")
    np.testing.assert_allclose(fit.reward, cli["values"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(sd, cli["sd"], rtol=1e-9, atol=1e-9)
    # A linear reward is 0 wherever the features are (the corridor's cell 2), whatever the weights: sd 0 there
    # alone; the prior's finite precision leaves every other cell some uncertainty.
    featureless = ~mdp.features.any(axis=1)
    assert featureless.any() and (sd[featureless] == 0).all() and (sd[~featureless] > 0).all()
    lower = intent.risk_averse_reward(fit.reward, sd, 2.0)
    goal = int(np.argmax(fit.reward))
    assert lower[goal] == fit.reward[goal]
    others = np.arange(mdp.n_states) != goal
    np.testing.assert_allclose(lower[others], (fit.reward - 2.0 * sd)[others])
    with pytest.raises(intent.IntentError) as raised:
        intent.risk_averse_reward(fit.reward, sd, -1.0)
    assert raised.value.field == "kappa"
    with pytest.raises(intent.IntentError, match="mlp"):
        intent.reward_sd(mdp, demos, fit.reward, model="mlp")


@pytest.mark.parametrize("concept,family,split", [("zone(yellow,3)", "present", "test"), ("2", "offset", "train")])
def test_the_scenes_of_a_concept_are_the_ones_the_cli_draws_pixel_for_pixel(tmp_path, concept, family, split):
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "scenes", "--concept", concept, "--concept-family", family,
                    "--split", split, "--positives", "3", "--negatives", "4", "--seed", "9", "--out",
                    str(tmp_path / "cli")], check=True)
    scenes = intent.scenes(concept, concept_family=family, split=split, positives=3, negatives=4, seed=9)
    assert [s.positive for s in scenes] == [True] * 3 + [False] * 4
    for i, scene in enumerate(scenes):
        stem = f"positives/positive-{i:03d}" if scene.positive else f"negatives/negative-{i - 3:03d}"
        scene.save_png(str(tmp_path / "py.png"))
        assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli" / f"{stem}.png").read_bytes(), stem
        scene.save(str(tmp_path / "py.json"))
        cli_document = json.loads((tmp_path / "cli" / f"{stem}.json").read_text())
        del cli_document["concept"]
        assert json.loads((tmp_path / "py.json").read_text()) == cli_document
        again = intent.Scene.load(str(tmp_path / "cli" / f"{stem}.json"))
        assert np.array_equal(again.render(), scene.render()) and again.kind == scene.kind
    with pytest.raises(intent.IntentError) as raised:
        intent.scenes("3", concept_family="between")
    assert raised.value.field == "concept_family"


@pytest.mark.parametrize("family,split,counts", [("grid", None, "fixed"), ("grid", "test-unseen", "random"),
                                                 ("sprite", "test-unseen", "random")])
def test_a_generated_world_is_the_one_the_cli_makes_pixel_for_pixel(tmp_path, family, split, counts):
    args = [os.environ["INTENT_BINARY"], "-q", "world", "--family", family, "--size", "8", "--seed", "5",
            "--counts", counts, "--out", str(tmp_path / "cli.json"), "--png", str(tmp_path / "cli.png")]
    if split:
        args += ["--split", split]
    subprocess.run(args, check=True)
    world = intent.World.generate(8, 5, family=family, split=split, counts=counts)
    world.save(str(tmp_path / "py.json"))
    world.save_png(str(tmp_path / "py.png"))
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    picture = world.render()
    assert picture.dtype == np.uint8 and picture.shape[2] == 3
    assert picture.shape[1] % 8 == 0 and picture.shape[0] > picture.shape[1]  # 8 cells across, a caption below
    assert len(np.unique(picture.reshape(-1, 3), axis=0)) > 3  # terrain, objects, grid lines: not a blank


def test_walls_added_from_python_are_the_ones_the_cli_adds(tmp_path):
    intent.World.generate(8, 5).save(str(tmp_path / "w.json"))
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "world", "--family", "nav2d", "--from", str(tmp_path / "w.json"),
                    "--walls", "4", "--seed", "2", "--out", str(tmp_path / "cli.json")], check=True)
    walled = intent.World.load(str(tmp_path / "w.json")).with_walls(4, seed=2)
    walled.save(str(tmp_path / "py.json"))
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert json.loads((tmp_path / "py.json").read_text()) != json.loads((tmp_path / "w.json").read_text())
    with pytest.raises(intent.IntentError, match="walls"):
        walled.with_walls(-1)


def test_a_world_of_an_unknown_family_or_split_is_refused_naming_the_argument():
    with pytest.raises(intent.IntentError, match="family"):
        intent.World.generate(family="nav2d")
    with pytest.raises(intent.IntentError, match="split"):
        intent.World.generate(family="sprite", split="validation")
