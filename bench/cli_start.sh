#!/usr/bin/env bash
# Start-up cost of the CLI, whole commands timed over repeated runs (issue:
# fast start). intent runs the verbs that need no LibTorch itself; intent-torch
# (every verb) pays for loading LibTorch's libraries on each call.
#
#   bench/cli_start.sh [BUILD_DIR] [RUNS]      (default: build/release 20)
#
# Prints one table: the median and minimum wall time per command, and the
# ratio of intent-torch's median to intent's for the same command.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
runs=${2:-20}
intent=$build/cli/intent
torch=$build/cli/intent-torch
work=$(mktemp -d /tmp/intent-start.XXXXXX)
trap 'rm -rf "$work"' EXIT

# A 1,024-state MDP file (32 x 32 grid world) and 8 demonstrations in it.
"$intent" -q world --size 32 --seed 3 --out "$work/world.json" --mdp-out "$work/mdp.json"
"$intent" -q demos --world "$work/world.json" --count 8 --seed 1 --out "$work/demos.json"

# median and min of `runs` wall times (s) of the command "$@"
time_runs() {
  local times=() i t0 t1
  for ((i = 0; i < runs; i++)); do
    t0=$(date +%s%N)
    "$@" >/dev/null 2>&1
    t1=$(date +%s%N)
    times+=($(((t1 - t0) / 1000)))
  done
  printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR] = $1} END {printf "%.3f %.3f", a[int((NR + 1) / 2)] / 1e6, a[1] / 1e6}'
}

echo "| command | intent median s | intent min s | intent-torch median s | torch / intent |"
echo "|---|---:|---:|---:|---:|"
row() {
  local name=$1 target=$2
  shift 2
  read -r med min <<<"$(time_runs "$intent" "$@")"
  read -r tmed _ <<<"$(time_runs "$torch" "$@")"
  echo "| $name | $med | $min | $tmed | $(awk -v a="$tmed" -v b="$med" 'BEGIN {printf "%.1fx", a / b}') |"
  awk -v m="$med" -v t="$target" -v n="$name" 'BEGIN {if (m > t) printf "  over target (%s s): %s\n", t, n}' >&2
}
row "intent --version (target 0.15 s)" 0.15 --version
row "intent infer --model linear, 1,024-state MDP (target 0.5 s)" 0.5 \
  -q infer --mdp "$work/mdp.json" --demos "$work/demos.json" --model linear --out "$work/reward.json"
