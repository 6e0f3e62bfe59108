#!/usr/bin/env bash
# The end-to-end demo: infer a reward from the shipped demonstrations of an
# 8x8 grid task, score it against the true reward, and draw everything.
#   scripts/demo.sh [path/to/intent] [output dir]
set -euo pipefail
cd "$(dirname "$0")/.."
intent=${1:-build/release/cli/intent}
out=${2:-out}
mkdir -p "$out"
ex=data/examples

echo "== the task: $ex/grid8-world.json (picture: $out/world.png)"
"$intent" world --family grid --size 8 --seed 3 --out "$out/world.json" --png "$out/world.png"
cmp -s "$out/world.json" "$ex/grid8-world.json" || echo "note: regenerated world differs from the shipped one"

echo "== 16 expert demonstrations ($out/demos.png)"
"$intent" demos --world "$ex/grid8-world.json" --count 16 --seed 1 --out "$out/demos.json" --png "$out/demos.png"

echo "== MaxEnt IRL: tabular and linear rewards ($out/reward-tabular.png, $out/reward-linear.png)"
"$intent" infer --world "$ex/grid8-world.json" --demos "$ex/grid8-demos.json" --model tabular \
  --out "$out/reward-tabular.json" --png "$out/reward-tabular.png"
"$intent" infer --world "$ex/grid8-world.json" --demos "$ex/grid8-demos.json" --model linear \
  --out "$out/reward-linear.json" --png "$out/reward-linear.png"

echo "== scores under the true reward, NLL on held-out soft-expert demonstrations"
for model in tabular linear; do
  printf '%-8s ' "$model"
  "$intent" score --world "$ex/grid8-world.json" --reward "$out/reward-$model.json" --demos "$ex/grid8-heldout.json" \
    | tee "$out/score-$model.json"
done

echo "== a tabular MDP written by hand ($ex/corridor.mdp.json)"
"$intent" infer --mdp "$ex/corridor.mdp.json" --demos "$ex/corridor-demos.json" --out "$out/corridor-reward.json" \
  --png "$out/corridor-reward.png"
"$intent" score --mdp "$ex/corridor.mdp.json" --reward "$out/corridor-reward.json" --demos "$ex/corridor-demos.json"

prior=data/priors/sprite.pt
if [ -f "$prior" ]; then
  echo "== MandRIL: a reward for a held-out SpriteWorld task from 2 demonstrations, with the shipped prior"
  "$intent" world --rearrange "$ex/sprite-unseen-a.json" --seed 8 --out "$out/sprite-b.json" --png "$out/sprite-b.png"
  "$intent" infer --world "$ex/sprite-unseen-a.json" --demos "$ex/sprite-unseen-demos.json" --prior "$prior" \
    --model-out "$out/sprite-adapted.pt" --out "$out/sprite-reward-a.json" --png "$out/sprite-reward-a.png"
  echo "   ... applied to the rearranged environment B ($out/sprite-reward-b.png)"
  "$intent" infer --world "$ex/sprite-unseen-b.json" --model "$out/sprite-adapted.pt" --out "$out/sprite-reward-b.json" \
    --png "$out/sprite-reward-b.png"
  printf 'mandril  '
  "$intent" score --world "$ex/sprite-unseen-b.json" --reward "$out/sprite-reward-b.json" | tee "$out/score-mandril.json"
  echo "== planning with the inferred reward: B with 4 solid walls, BIT* + Ipopt ($out/plan-b.png)"
  "$intent" world --family nav2d --from "$ex/sprite-unseen-b.json" --walls 4 --seed 2 --out "$out/nav-b.json" --png "$out/nav-b.png"
  "$intent" plan --world "$out/nav-b.json" --reward "$out/sprite-reward-b.json" --planner bitstar --time 1 --refine ipopt \
    --out "$out/plan-b.json" --png "$out/plan-b.png"
  echo "   ... the same with the true reward, for comparison ($out/plan-b-true.png)"
  "$intent" plan --world "$out/nav-b.json" --true-reward --planner bitstar --time 1 --out "$out/plan-b-true.json" --png "$out/plan-b-true.png"
fi
goal=data/goals/posterior.pt
if [ -f "$goal" ]; then
  concept=data/goals/examples/near
  echo "== a goal classifier (the concept posterior) for a held-out concept from 5 positive images ($concept/sheet.png)"
  "$intent" goal learn --prior "$goal" --positives-dir "$concept/positives" --out "$out/goal-near.pt"
  echo "   ... scored on fresh scenes of the same concept ($out/goal-scenes/sheet.png)"
  "$intent" -q scenes --concept "$(sed -n 's/.*"spec": "\(.*\)".*/\1/p' "$concept/concept.json")" --split test \
    --positives 5 --negatives 5 --seed 12 --out "$out/goal-scenes"
  for kind in positives negatives; do
    "$intent" goal score --model "$out/goal-near.pt" --images-dir "$out/goal-scenes/$kind" > "$out/goal-scores-$kind.json"
    printf '%-9s p(success): %s\n' "$kind" "$(grep -o '"p_success": [0-9.e-]*' "$out/goal-scores-$kind.json" | cut -d' ' -f2 | \
      awk '{printf "%.2f ", $1}')"
  done
  scene=$(grep -l '"hard negative"' "$out"/goal-scenes/negatives/*.json | sed -n 1p) # sed, not head: no SIGPIPE under pipefail
  echo "== a classifier-driven goal: in $scene, move the object the goal is about (the model chooses it)"
  echo "   to where the classifier sees success ($out/plan-goal.png)"
  "$intent" plan --scene "$scene" --goal "$out/goal-near.pt" --time 0.5 \
    --out "$out/plan-goal.json" --png "$out/plan-goal.png"
fi
echo "== done: pictures and files in $out/"
