#!/usr/bin/env bash
# The Objectworld benchmark (issue 38; data/benchmarks/objectworld/README.md):
# an Objectworld task set built by scripts/objectworld-tasks.py from the
# benchmark's rule, MandRIL (an mlp prior) meta-trained on its train tasks,
# and eval irl on its test layouts: MandRIL against deep MaxEnt IRL from
# scratch (an mlp of the prior's width, Adam tuned per K on the validation
# tasks) and linear MaxEnt IRL, at K = 1, 2, 4, 16, 64; then the table.
# About 5 minutes on 2 cores. Not part of make test (a slice of it is).
#
#   scripts/objectworld-benchmark.sh [OUT_DIR]      # default data/benchmarks/objectworld
#   INTENT=... ITERATIONS=2000 INNER_LR=0.1 HIDDEN=32 SEED=0 scripts/objectworld-benchmark.sh
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-data/benchmarks/objectworld}
INTENT=${INTENT:-build/release/cli/intent}
ITERATIONS=${ITERATIONS:-2000}
INNER_LR=${INNER_LR:-0.1}
HIDDEN=${HIDDEN:-32}
SEED=${SEED:-0}
WORK=${WORK:-build/objectworld}  # the task set and the prior (not shipped: 20 MB; the script remakes them)
mkdir -p "$OUT"
python3 scripts/objectworld-tasks.py "$WORK/tasks" --seed "$SEED"
"$INTENT" meta-train --task-set "$WORK/tasks" --model mlp --iterations "$ITERATIONS" --inner-lr "$INNER_LR" \
  --hidden "$HIDDEN" --validate-every 100 --seed "$SEED" --out "$WORK/prior.pt" | tee "$OUT/meta-train.json"
cp "$WORK/prior.pt.curves.png" "$OUT/meta-train-curves.png"
"$INTENT" eval irl --task-set "$WORK/tasks" --prior "$WORK/prior.pt" --methods mandril,scratch,linear \
  --shots 1,2,4,16,64 --out "$OUT/eval"
python3 scripts/objectworld-table.py "$OUT/eval/results.csv" > "$OUT/table.md"
cat "$OUT/table.md"
