"""The shipped MandRIL prior and FLO prior, used from Python."""

import os
import subprocess

import numpy as np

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
