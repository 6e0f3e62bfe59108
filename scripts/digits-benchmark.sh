#!/usr/bin/env bash
# The handwritten-digits benchmark (issue 38; data/benchmarks/digits/README.md):
# an image set of the UCI digits built by scripts/digits-image-set.py (digits
# 0-5 train, 6 validation, 7-9 test), FLO (the convnet) meta-trained on it,
# and goal eval on the test digits: FLO against the pixel nearest-positive
# baseline, the trunk baselines on the prior's meta-trained trunk and a
# classifier trained from scratch, at K = 1 and 5; then the paired table.
# About 10 minutes on 2 cores. Not part of make test (a slice of it is).
#
#   scripts/digits-benchmark.sh [OUT_DIR]          # default data/benchmarks/digits
#   INTENT=... ITERATIONS=4000 SEED=0 EPISODES=40 scripts/digits-benchmark.sh
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-data/benchmarks/digits}
INTENT=${INTENT:-build/release/cli/intent}
ITERATIONS=${ITERATIONS:-4000}
SEED=${SEED:-0}
EPISODES=${EPISODES:-40}
WORK=${WORK:-build/digits-benchmark}  # the image set and the prior (not shipped; the script remakes them)
mkdir -p "$OUT" "$WORK"
/usr/bin/python3 scripts/digits-image-set.py "$WORK/set"
"$INTENT" goal meta-train --image-set "$WORK/set" --image-px 32 --dihedral-concepts --pooled --shots 1,5 \
  --iterations "$ITERATIONS" --validate-every 250 --seed "$SEED" --out "$WORK/prior.pt" | tee "$OUT/meta-train.json"
cp "$WORK/prior.pt.curves.png" "$OUT/meta-train-curves.png"
"$INTENT" goal eval --image-set "$WORK/set" --prior "$WORK/prior.pt" --pretrained "$WORK/prior.pt" \
  --methods flo,pixel,trunk-distance,trunk-head,scratch --shots 1,5 --episodes "$EPISODES" --out "$OUT/eval"
for baseline in pixel trunk-distance trunk-head scratch; do
  echo "## flo - $baseline (ROC-AUC), paired by episode"
  python3 scripts/goal_eval_paired.py "$OUT/eval/results.csv" "$OUT/eval/results.csv" --method "$baseline" \
    --method-after flo
done | tee "$OUT/paired.md"
