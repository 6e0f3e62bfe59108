#!/usr/bin/env bash
# Draws the pictures of docs/gallery.md into docs/images/ with the commands the gallery shows.
#   scripts/gallery.sh [path/to/intent]
set -euo pipefail
cd "$(dirname "$0")/.."
intent=${1:-build/release/cli/intent}
img=docs/images
work=$(mktemp -d /tmp/intent-gallery.XXXXXX)
trap 'rm -rf "$work"' EXIT
ex=data/examples

# A grid task, its demonstrations, and rewards inferred from them (tabular, with its uncertainty).
"$intent" world --family grid --size 8 --seed 3 --out "$work/world.json" --png "$img/world.png"
"$intent" demos --world "$ex/grid8-world.json" --count 16 --seed 1 --out "$work/demos.json" --png "$img/demos.png"
"$intent" infer --world "$ex/grid8-world.json" --demos "$ex/grid8-demos.json" --model tabular --uncertainty \
  --out "$work/reward.json" --png "$img/reward-tabular.png" --sd-png "$img/reward-sd.png"
# SpriteWorld: a task rendered from sprites, and every sprite.
"$intent" world --family sprite --seed 4 --out "$work/sprite.json" --png "$img/sprite-world.png"
"$intent" sprites --png "$img/sprites.png" --zoom 2
# Tabletop scenes of a goal concept: positives and hard negatives on one sheet.
"$intent" -q scenes --concept "near(3,17,14)" --split test --positives 4 --negatives 4 --seed 12 --out "$work/scenes"
cp "$work/scenes/sheet.png" "$img/scenes-sheet.png"
echo "pictures in $img/"
