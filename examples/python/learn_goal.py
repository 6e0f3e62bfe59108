"""Learn a goal classifier (the concept posterior) from five images of success, print what it believes the goal
is, and score new scenes.

    PYTHONPATH=build/release/python python3 examples/python/learn_goal.py [IMAGES_DIR]

IMAGES_DIR holds positives/ and negatives/ as `intent scenes` writes them
(default: made here with `intent scenes` for a held-out zone concept).
"""

import pathlib
import subprocess
import sys
import tempfile

import numpy as np

import intent

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    if len(sys.argv) > 1:
        scenes = pathlib.Path(sys.argv[1])
    else:
        scenes = pathlib.Path(tempfile.mkdtemp()) / "zone"
        subprocess.run([str(ROOT / "build/release/cli/intent"), "-q", "scenes", "--concept-family", "zone",
                        "--concept", "0", "--positives", "15", "--negatives", "10", "--out", str(scenes)], check=True)
    positives = sorted(str(p) for p in (scenes / "positives").glob("*.png"))
    negatives = sorted(str(p) for p in (scenes / "negatives").glob("*.png"))
    classifier = intent.GoalClassifier.learn(str(ROOT / "data/goals/posterior.pt"), positives[:5])
    for h in classifier.hypotheses[:3]:
        print("  believes:", h["text"])
    p_pos, p_neg = classifier.score(positives[5:]), classifier.score(negatives)
    z_pos, z_neg = classifier.log_odds(positives[5:]), classifier.log_odds(negatives)
    auc = np.mean([(a > b) + 0.5 * (a == b) for a in z_pos for b in z_neg])
    print(f"learned from 5 positives; held-out positives p = {p_pos.mean():.2f}, negatives p = {p_neg.mean():.2f}, "
          f"AUC {auc:.2f}")


if __name__ == "__main__":
    main()
