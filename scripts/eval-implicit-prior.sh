#!/usr/bin/env bash
# Issue 36's table: a typed prior meta-trained by implicit gradients (MAP its rule) against the
# MAML-trained typed prior it started from, the tuned tied-linear MAP (a rival) and linear MaxEnt, on
# held-out types demonstrated four ways: the optimal expert, the soft expert at beta = 1 and 3, and the
# optimal expert in worlds that slip 0.1. Every run is on the same test tasks (one seed), so runs pair
# task by task (scripts/paired_evd.py). Run once, after every choice was made on training-split
# validation tasks.
#
#   [SETTING=validation] [TASKS=128] scripts/eval-implicit-prior.sh IMPLICIT.pt MAML.pt OUT [extra flags]
#
# (SETTING=validation: training-split tasks apart from the tuning tasks, where choices are made; extra
# flags go to every eval irl, e.g. --size 16.)
# Writes OUT/SETTING/{implicit,maml}/ (each eval irl's results.csv, summary.md, PNGs) and
# OUT/SETTING/paired.md (the implicit prior's mandril-map against the MAML prior's mandril and
# mandril-map).
set -euo pipefail
INTENT=${INTENT:-build/release/cli/intent}
implicit=$1 maml=$2 out=$3
shift 3
common=(--setting "${SETTING:-test-unseen}" --counts random --shots 1,4,16 --tasks "${TASKS:-128}" --tuning-tasks 8)
for setting in optimal soft-b1 soft-b3 slip01; do
  case $setting in
    optimal) flags=() ;;
    soft-b1) flags=(--demo-policy soft --rationality 1) ;;
    soft-b3) flags=(--demo-policy soft --rationality 3) ;;
    slip01) flags=(--slip 0.1) ;;
  esac
  "$INTENT" -q eval irl --prior "$implicit" "${common[@]}" "${flags[@]}" "$@" \
    --methods mandril-map,tied-linear,linear,oracle-roles --out "$out/$setting/implicit"
  "$INTENT" -q eval irl --prior "$maml" "${common[@]}" "${flags[@]}" "$@" \
    --methods mandril,mandril-map --out "$out/$setting/maml"
  {
    echo "## $setting: implicit prior (mandril-map) − MAML prior (mandril, its gradient steps)"
    python3 scripts/paired_evd.py "$out/$setting/implicit/results.csv" "$out/$setting/maml/results.csv" \
      --method-a mandril-map --method-b mandril
    echo
    echo "## $setting: implicit prior (mandril-map) − MAML prior (mandril-map, its implicit-step prior)"
    python3 scripts/paired_evd.py "$out/$setting/implicit/results.csv" "$out/$setting/maml/results.csv" \
      --method-a mandril-map --method-b mandril-map
  } > "$out/$setting/paired.md"
done
