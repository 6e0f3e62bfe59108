#!/usr/bin/env bash
# The design choices of the digits benchmark, made on its validation concept
# (digit 6) alone: each FLO variant meta-trained on digits 0-5 and scored
# with 40 episodes at K = 1 and 5 beside the pixel baseline and the trunk
# baselines (on the pretrained net where --pretrain-trunk wrote one, else on
# the prior's own trunk). Writes data/benchmarks/digits/validation-sweep.md.
# About 45 minutes on 2 cores (two variants at a time).
#
#   scripts/digits-sweep.sh [WORK_DIR]      # default build/digits-sweep
set -euo pipefail
cd "$(dirname "$0")/.."
INTENT=${INTENT:-build/release/cli/intent}
WORK=${1:-build/digits-sweep}
mkdir -p "$WORK"
[ -f "$WORK/set/images.json" ] || /usr/bin/python3 scripts/digits-image-set.py "$WORK/set" > /dev/null
run() {
  local name=$1 px=$2 iterations=$3; shift 3
  [ -f "$WORK/$name.pt" ] || "$INTENT" goal meta-train --image-set "$WORK/set" --image-px "$px" --shots 1,5 \
    --iterations "$iterations" --seed 0 --threads 1 --out "$WORK/$name.pt" "$@" > "$WORK/$name.log" 2>&1
  local trunk="$WORK/$name.pt"
  [ -f "$WORK/$name.pt.pretrained.pt" ] && trunk="$WORK/$name.pt.pretrained.pt"
  "$INTENT" goal eval --image-set "$WORK/set" --split validation --prior "$WORK/$name.pt" --pretrained "$trunk" \
    --methods flo,pixel,trunk-distance,trunk-head --shots 1,5 --episodes 40 --out "$WORK/$name-val" > /dev/null 2>&1
}
variants=(  # name, image side, iterations, options
  "base 32 4000"
  "no-augment 32 4000 --augment false"
  "head-only 32 4000 --head-only"
  "wide 32 4000 --channels 64 --hidden 64"
  "pretrain 32 4000 --pretrain-trunk 2000"
  "dihedral 32 4000 --dihedral-concepts"
  "dihedral-pretrain 32 4000 --dihedral-concepts --pretrain-trunk 2000"
  "dihedral-query16 32 4000 --dihedral-concepts --query 16"
  "dihedral-px64 64 2000 --dihedral-concepts"
  "dihedral-pooled 32 4000 --dihedral-concepts --pooled"
  "dihedral-pooled-8k 32 8000 --dihedral-concepts --pooled"
)
for ((i = 0; i < ${#variants[@]}; i += 2)); do
  run ${variants[i]} &
  if ((i + 1 < ${#variants[@]})); then run ${variants[i + 1]} & fi
  wait
done
{
  echo "| variant | flo K=1 | flo K=5 | trunk-distance K=5 | trunk-head K=5 | pixel K=1 | pixel K=5 |"
  echo "|---|---:|---:|---:|---:|---:|---:|"
  for v in "${variants[@]}"; do
    name=${v%% *}
    cell() { grep "^| digit 6 | $1 | $2 |" "$WORK/$name-val/summary.md" | awk -F'|' '{print $6}' | awk '{print $1}'; }
    echo "| $name | $(cell flo 1) | $(cell flo 5) | $(cell trunk-distance 5) | $(cell trunk-head 5) | $(cell pixel 1) | $(cell pixel 5) |"
  done
} | tee data/benchmarks/digits/validation-sweep.md
