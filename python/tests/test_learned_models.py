"""The shipped MandRIL prior and FLO prior, used from Python."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import intent
from conftest import EXAMPLES, SOURCE


def test_the_grid_prior_adapted_to_four_demos_puts_its_highest_reward_on_the_goal():
    prior = intent.RewardPrior.load(str(SOURCE / "data" / "priors" / "grid8.pt"))
    for seed in (1, 2, 3):
        world = intent.World.generate(size=8, seed=seed)
        goal_cells = set(np.flatnonzero(world.true_reward() == world.true_reward().max()))
        adapted = prior.adapt(world, world.expert_demos(count=4, seed=seed))
        reward = adapted.reward(world)
        assert reward.shape == (64,)
        assert int(np.argmax(reward)) in goal_cells, seed


def test_a_typed_prior_adapts_by_map_on_request_converges_and_finds_the_goal():
    prior = intent.RewardPrior.load(str(SOURCE / "data" / "priors" / "grid8-typed.pt"))
    assert not prior.has_learned_precision  # meta-trained by MAML: gradient steps are its default
    for seed in (1, 2, 3):
        world = intent.World.generate(size=8, seed=seed)
        goal_cells = set(np.flatnonzero(world.true_reward() == world.true_reward().max()))
        adapted = prior.adapt(world, world.expert_demos(count=4, seed=seed), adaptation="map")
        how = adapted.metadata["adaptation"]
        assert how["method"] == "map" and how["converged"] and how["gradient_norm"] <= 1e-6, how
        assert int(np.argmax(adapted.reward(world))) in goal_cells, seed
    with pytest.raises(intent.IntentError, match="adaptation"):
        prior.adapt(world, world.expert_demos(count=1), adaptation="newton")
    # A prior meta-trained by implicit gradients holds a learned precision: MAP is its default.
    implicit = intent.RewardPrior.load(str(SOURCE / "data" / "priors" / "grid8-implicit.pt"))
    assert implicit.has_learned_precision
    how = implicit.adapt(world, world.expert_demos(count=4)).metadata["adaptation"]
    assert how["method"] == "map" and how["prior"] == "learned" and how["converged"], how


def test_a_goal_classifier_learned_from_five_positives_separates_new_positives_from_negatives(tmp_path):
    concept = tmp_path / "concept"
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "scenes", "--concept-family", "zone", "--concept", "0", "--positives", "15",
                    "--negatives", "10", "--seed", "4", "--out", str(concept)], check=True)
    positives = sorted(str(p) for p in (concept / "positives").glob("*.png"))
    negatives = sorted(str(p) for p in (concept / "negatives").glob("*.png"))
    classifier = intent.GoalClassifier.learn(str(SOURCE / "data" / "goals" / "flo.pt"), positives[:5])
    p_pos, p_neg = classifier.score(positives[5:]), classifier.score(negatives)
    assert p_pos.shape == (10,) and p_neg.shape == (10,)
    # The ROC-AUC of held-out positives against negatives.
    auc = np.mean([(a > b) + 0.5 * (a == b) for a in p_pos for b in p_neg])
    assert auc > 0.8, auc
    # Arrays are input too: uint8 [N, H, W, 3], RGB.
    noise = np.random.default_rng(0).integers(0, 256, size=(3, 64, 64, 3), dtype=np.uint8)
    p = classifier.score(noise)
    assert p.shape == (3,) and np.all((p >= 0) & (p <= 1))


def test_the_concept_posterior_learns_an_offset_says_so_in_words_and_ranks_by_log_odds(tmp_path):
    concept = tmp_path / "offset"
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "scenes", "--concept", "offset(13,40,17,0,4)", "--split", "test",
                    "--positives", "15", "--negatives", "10", "--seed", "5", "--out", str(concept)], check=True)
    positives = sorted(str(p) for p in (concept / "positives").glob("*.png"))
    negatives = sorted(str(p) for p in (concept / "negatives").glob("*.png"))
    classifier = intent.GoalClassifier.learn(str(SOURCE / "data" / "goals" / "posterior.pt"), positives[:5])
    assert classifier.method == "posterior"
    top = classifier.hypotheses[0]
    assert top["family"] == "offset", top
    assert 0.5 < top["mass"] <= 1.0, top
    z_pos, z_neg = classifier.log_odds(positives[5:]), classifier.log_odds(negatives)
    auc = np.mean([(a > b) + 0.5 * (a == b) for a in z_pos for b in z_neg])
    assert auc > 0.9, auc
    # p is σ of the log-odds.
    np.testing.assert_allclose(classifier.score(negatives), 1 / (1 + np.exp(-z_neg)), rtol=1e-12)
    # A FLO model has no hypotheses and no explanation.
    flo = intent.GoalClassifier.load(str(SOURCE / "data" / "goals" / "flo.pt"))
    assert flo.hypotheses == [] and flo.explanation is None


def test_the_concept_posterior_names_a_category_and_flags_noise_it_cannot_explain(tmp_path):
    # Five different yellow objects in the pale yellow zone: the colour, not one of its shapes.
    concept = tmp_path / "yellow"
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "scenes", "--concept", "zone(yellow,3)", "--positives", "5",
                    "--negatives", "0", "--seed", "3", "--out", str(concept)], check=True)
    positives = sorted(str(p) for p in (concept / "positives").glob("*.png"))
    prior = str(SOURCE / "data" / "goals" / "posterior.pt")
    classifier = intent.GoalClassifier.learn(prior, positives)
    top = classifier.hypotheses[0]
    assert top["concept"] == "zone(yellow,3)" and top["also"] is None, top
    e = classifier.explanation
    assert len(e["explained"]) == 5 and e["confidence"] > 0.9, e
    # The third replaced by a scene with no yellow object (the guide's example): it is the one not explained,
    # and the model says what it read there instead.
    other = tmp_path / "other"
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "scenes", "--concept", "present(17)", "--positives", "1",
                    "--negatives", "0", "--seed", "6", "--out", str(other)], check=True)
    mixed = intent.GoalClassifier.learn(prior, positives[:2] + [str(other / "positives" / "positive-000.png")]
                                        + positives[3:]).explanation
    assert mixed["explained"] == [True, True, False, True, True], mixed
    assert mixed["reasons"][2].startswith("no yellow object is read"), mixed
    assert [r for k, r in enumerate(mixed["reasons"]) if k != 2] == [""] * 4, mixed
    # Uniform noise: no object is confidently detected, and the model says so.
    noise = np.random.default_rng(1).integers(0, 256, size=(5, 64, 64, 3), dtype=np.uint8)
    try:
        flagged = intent.GoalClassifier.learn(prior, noise).explanation
    except intent.IntentError as error:  # nothing at all detected: refused, which is as good
        assert "no object was detected" in str(error)
    else:
        assert flagged["warns"] and "no object was confidently detected" in flagged["text"], flagged


def test_a_prior_of_the_example_image_set_knows_its_own_pictures_from_noise(tmp_path):
    prior = str(tmp_path / "blue.prior.pt")
    subprocess.run([os.environ["INTENT_BINARY"], "-q", "goal", "meta-train", "--image-set",
                    str(SOURCE / "examples" / "image-set"), "--image-px", "32", "--iterations", "100",
                    "--shots", "1,5", "--query", "6", "--seed", "0", "--out", prior], check=True)
    flo = intent.GoalClassifier.load(prior)
    pictures = sorted(str(p) for p in (SOURCE / "examples" / "image-set" / "red-disc" / "positives").glob("*.png"))
    own = flo.familiarity(pictures[:5])
    assert not own["warns"] and len(own["familiar"]) == 5, own
    noise = np.random.default_rng(2).integers(0, 256, size=(5, 32, 32, 3), dtype=np.uint8)
    strange = flo.familiarity(noise)
    assert strange["warns"] and strange["confidence"] < 0.05 and "do not look like" in strange["text"], strange
    # A classifier learned from it no longer holds the record (adaptation moves the trunk); a net written
    # without it never did.
    assert intent.GoalClassifier.learn(flo, pictures[:5]).familiarity(pictures[:5]) is None
    pretrained = intent.GoalClassifier.load(str(SOURCE / "data" / "goals" / "flo.pt.pretrained.pt"))
    assert pretrained.familiarity(noise[:1]) is None


def test_a_hand_made_task_set_meta_trains_from_python_and_its_prior_beats_linear_irl_from_scratch(tmp_path):
    task_set = str(SOURCE / "examples" / "task-set")
    assert [len(intent.Tasks.load(task_set).split(s)) for s in ("train", "validation", "test")] == [24, 8, 16]
    seen = []
    prior = intent.meta_train(str(tmp_path / "rooms.pt"), task_set=task_set, iterations=300, validation_every=50,
                              progress=lambda done, total: seen.append((done, total)))
    assert seen == [(t, 300) for t in range(1, 301)]
    assert prior.metadata["training"]["task_set"] == task_set
    out = intent.eval_irl(prior=str(tmp_path / "rooms.pt"), task_set=task_set, methods=["mandril", "linear"],
                          shots=[1])
    assert out["size"] == 5 and len(out["rows"]["evd"]) == 2 * 16  # every test task of the set
    paired = next(p for p in out["summary"]["paired"] if p["baseline"] == "linear")
    assert paired["hi"] < 0, paired  # MandRIL's EVD below linear IRL's, the 95% CI of the difference too


def test_a_task_set_of_mdps_holds_them_in_place_of_worlds(tmp_path):
    subprocess.run([sys.executable, str(SOURCE / "scripts" / "objectworld-tasks.py"), str(tmp_path / "ow"), "--size",
                    "6", "--objects", "4", "--train", "2", "--validation", "1", "--test", "1"], check=True)
    tasks = intent.Tasks.load(str(tmp_path / "ow"))
    assert (tasks.family, tasks.size, len(tasks)) == ("mdp", 0, 4)
    assert tasks.feature_names[:2] == ["distance to outer colour 0", "distance to outer colour 1"]
    test = tasks.split("test")[0]
    assert test.support is None and test.query is None
    assert test.support_mdp.n_states == 36 and test.query_mdp.n_actions == 5


def test_a_progress_callback_that_raises_stops_meta_training_with_its_own_error(tmp_path):
    def stop(done, total):
        if done == 3:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        intent.meta_train(str(tmp_path / "p.pt"), task_set=str(SOURCE / "examples" / "task-set"), iterations=10,
                          progress=stop)
    assert not (tmp_path / "p.pt").exists()
    with pytest.raises(intent.IntentError, match="iterations"):
        intent.meta_train(str(tmp_path / "p.pt"), iterations=0)


def test_eval_irl_reproduces_the_shipped_results_csv():
    # The same protocol as `intent eval irl` (data/priors/README.md), from Python: row for row. On the
    # machine that wrote the file every field matches to the 6 digits results.csv keeps; another CPU
    # (the build is -march=native) may round the last of them otherwise, so numbers are compared to 1e-4.
    shipped = SOURCE / "data" / "priors" / "eval" / "grid8-typed-fixed-test-seen" / "results.csv"
    out = intent.eval_irl(
        prior=str(SOURCE / "data" / "priors" / "grid8-typed.pt"),
        methods=["mandril", "tied-linear", "oracle-roles", "linear"],
        setting="test-seen",
        shots=[1, 4],
        tasks=128,
    )
    assert (out["family"], out["size"]) == ("grid", 8)
    r = out["rows"]
    lines = shipped.read_text().splitlines()
    assert lines[0] == "method,shots,task,evd,success,obstacle_auc,argmax,sd_coverage,sd_error_auc"
    assert len(lines) - 1 == len(r["method"])
    for i, line in enumerate(lines[1:]):
        method, shots, task, evd, success, auc, argmax, coverage, error_auc = line.split(",")
        assert (method, int(shots), int(task), int(argmax)) == (
            r["method"][i], int(r["shots"][i]), int(r["task"][i]), int(r["argmax"][i])), line
        for key, value in (("evd", evd), ("success", success), ("obstacle_auc", auc),
                           ("sd_coverage", coverage), ("sd_error_auc", error_auc)):
            assert abs(r[key][i] - float(value)) <= 1e-4 * max(1.0, abs(float(value))), (line, key, r[key][i])
    assert out["tuning"]["tied-linear"]["4"]["b0"] < 0  # "an unknown object is probably bad"
    # The summary is summary.md's table, from the library: the same numbers to the 3 decimals it shows.
    table = {}
    for line in shipped.with_name("summary.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 8 and cells[1].isdigit():
            table[(cells[0], int(cells[1]))] = cells[2]
    for cell in out["summary"]["methods"]:
        label = next(k for k in table if k[0].split(" ")[0] == cell["method"] and k[1] == cell["shots"])
        mean, ci = (float(v) for v in table[label].split(" ± "))
        assert abs(cell["evd"]["mean"] - mean) <= 5e-4 and abs(cell["evd"]["ci"] - ci) <= 5e-4, (label, cell["evd"])


def test_goal_eval_reproduces_the_shipped_results_csv_and_summary():
    # `intent goal eval --posterior data/goals/posterior.pt --split train --methods posterior,posterior-exact
    # --shots 5` (data/goals/README.md), from Python: row for row, and summary.md's numbers.
    shipped = SOURCE / "data" / "goals" / "eval-train-posterior"
    out = intent.goal_eval(posterior=str(SOURCE / "data" / "goals" / "posterior.pt"), split="train",
                           methods=["posterior", "posterior-exact"], shots=[5])
    r = out["rows"]
    lines = shipped.joinpath("results.csv").read_text().splitlines()
    assert lines[0] == ("method,family,shots,concept,spec,held_out_type,accuracy,roc_auc,roc_auc_hard,flagged,named,"
                        "calibration_error")
    assert len(lines) - 1 == len(r["method"])
    for i, line in enumerate(lines[1:]):
        head, spec, tail = line.split('"')
        method, family, shots, concept, _ = head.split(",")
        _, held_out, accuracy, auc, auc_hard, flagged, named, calibration = tail.split(",")
        assert (method, family, spec, int(shots), int(concept), int(held_out)) == (
            r["method"][i], r["family"][i], r["spec"][i], int(r["shots"][i]), int(r["concept"][i]),
            int(r["held_out_type"][i])), line
        for key, value in (("accuracy", accuracy), ("roc_auc", auc), ("roc_auc_hard", auc_hard),
                           ("flagged", flagged), ("named", named), ("calibration_error", calibration)):
            assert abs(r[key][i] - float(value)) <= 1e-4 * max(1.0, abs(float(value))), (line, key, r[key][i])
    table = {}
    for line in shipped.joinpath("summary.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 10 and cells[2].isdigit():
            table[(cells[0], cells[1])] = float(cells[4].split(" ")[0])  # the ROC-AUC mean
    assert out["summary"]["families"] == ["present", "zone", "near", "offset", "all"]
    for cell in out["summary"]["cells"]:
        assert abs(cell["roc_auc"]["mean"] - table[(cell["family"], cell["method"])]) <= 5e-4, cell


def test_eval_plan_reproduces_the_shipped_results_csv_in_a_fresh_process():
    # OMPL draws from one stream per process, seeded by its first plan: the protocol reproduces a shipped
    # table when it is its process's first planning, as it was in `intent eval plan` (data/planning/README.md).
    shipped = SOURCE / "data" / "planning" / "eval" / "grid8-typed-small"
    script = f"""
import json, intent
out = intent.eval_plan(prior={str(SOURCE / "data" / "priors" / "grid8-typed.pt")!r}, setting="test-unseen",
                       counts="random", tasks=4, shots=4, walls=4, risks=[0, 10], tuning_tasks=4, time=60,
                       iterations=2000)
r = out["rows"]
print(json.dumps({{"rows": {{k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in r.items()}},
                  "settings": out["settings"], "chosen": out["chosen_risk"]}}))
"""
    run = subprocess.run([sys.executable, "-c", script], check=True, capture_output=True, text=True,
                         env=dict(os.environ), timeout=600)
    out = json.loads(run.stdout)
    r = out["rows"]
    lines = shipped.joinpath("results.csv").read_text().splitlines()
    made_by = shipped.joinpath("instruction_set.txt").read_text().strip()
    assert lines[0] == ("task,reward,risk,solved,failure,success,feasible,cost,unrefined_cost,refine_iterations,"
                        "refine_converged,message")
    assert len(lines) - 1 == len(r["task"])
    for i, line in enumerate(lines[1:]):
        (task, reward, risk, solved, failure, success, feasible, cost, unrefined, iterations, converged,
         message) = line.split(",", 11)
        assert (int(task), reward == "true", float(risk), int(solved), failure, int(success), int(feasible),
                int(converged), message.strip('"')) == (
            int(r["task"][i]), bool(r["truth"][i]), r["risk"][i], int(r["solved"][i]), r["failure"][i],
            int(r["success"][i]), int(r["feasible"][i]), int(r["refine_converged"][i]), r["message"][i]), line
        assert float(cost) <= float(unrefined) * (1 + 1e-9), line  # refinement never raises the cost
        # A build for the instruction set that made the table (instruction_set.txt beside it) gives its
        # costs to rounding. Another rounds differently inside the planner (the true reward's plans too),
        # which BIT* and Ipopt carry to ~0.3% of a path's cost; the outcomes stay the same.
        tolerance = 1e-4 if intent.__isa__ == made_by else 1e-2
        assert abs(r["cost"][i] - float(cost)) <= tolerance * max(1.0, abs(float(cost))), line
    assert out["chosen"] == 0 and [s["label"] for s in out["settings"]] == ["true", "inferred", "inferred, risk 10"]
