#!/usr/bin/env bash
# The handwritten-digits benchmark (issue 38; data/benchmarks/digits/README.md):
# an image set of the UCI digits built by scripts/digits-image-set.py (digits
# 0-5 train, 6 validation, 7-9 test), FLO (the convnet) meta-trained on it,
# and goal eval on the test digits: FLO against the pixel nearest-positive
# baseline, the trunk baselines on the prior's meta-trained trunk and a
# classifier trained from scratch, at K = 1 and 5; then the paired table and
# how often goal learn warns that supports of test digits and of pictures from
# elsewhere do not look like the training digits.
# About 4 minutes on 2 cores. Not part of make test (a slice of it is).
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
# The familiarity warning: 20 supports of 5 pictures from each source (the test digits, a training digit,
# and pictures from elsewhere: 8x8 grey uniform noise, tabletop scenes, the example image set's blue discs),
# and how many of them goal learn warns about.
mkdir -p "$WORK/elsewhere/noise"
"$INTENT" -q scenes --concept-family zone --positives 100 --negatives 0 --seed 3 --out "$WORK/elsewhere/scenes" > /dev/null
/usr/bin/python3 - "$WORK/elsewhere/noise" <<'PY'
import random, struct, sys, zlib
def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
rng = random.Random(1)
for k in range(100):
    raw = b"".join(b"\x00" + bytes(rng.randrange(256) for _ in range(8)) for _ in range(8))
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 8, 8, 8, 0, 0, 0, 0)) + \
        chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")
    open(f"{sys.argv[1]}/{k:03d}.png", "wb").write(png)
PY
{
  echo "| pictures | supports warned about |"
  echo "|---|---:|"
  for source in "$WORK/set/digit-7/positives" "$WORK/set/digit-8/positives" "$WORK/set/digit-9/positives" \
    "$WORK/set/digit-0/positives" "$WORK/elsewhere/noise" "$WORK/elsewhere/scenes/positives" \
    examples/image-set/blue-disc/positives; do
    warned=0
    for t in $(seq 1 20); do
      files=$(ls "$source"/*.png | shuf -n 5 --random-source=<(yes "$t"))
      # shellcheck disable=SC2086
      if "$INTENT" goal learn --prior "$WORK/prior.pt" --positives $files --out "$WORK/elsewhere/model.pt" 2> /dev/null |
        grep -q '"warns": true'; then warned=$((warned + 1)); fi
    done
    echo "| ${source#"$WORK/"} | $warned / 20 |"
  done
} | tee "$OUT/familiarity.md"
