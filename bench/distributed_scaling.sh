#!/usr/bin/env bash
# Meta-training throughput across MPI ranks on this machine: meta-iterations/s,
# speedup and parallel efficiency against one rank, and the communication
# share (rank 0's time in the gradient all-gather, waiting for slower ranks
# included), for MandRIL (sprite CNN) and FLO (tabletop).
#
#   bench/distributed_scaling.sh [INTENT_BINARY] [RANKS ...]     (default: build/release/cli/intent 1 2)
#   ITERATIONS_MANDRIL=80 ITERATIONS_FLO=60 bench/distributed_scaling.sh
#
# Each rank computes meta-batch / P tasks per iteration with one thread; the
# meta-batch (8) is the same for every P, so every P computes the same run.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/release/cli/intent}
shift || true
ranks=("$@")
if [[ ${#ranks[@]} -eq 0 ]]; then ranks=(1 2); fi
# Loopback only; no cross-process memory attach (containers often forbid it).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

declare -A configs=(
  [mandril]="meta-train --family sprite --meta-batch 8 --validate-every 0 --threads 1 --checkpoint-every 1e9 --seed 0 --iterations ${ITERATIONS_MANDRIL:-80}"
  [flo]="goal meta-train --family tabletop --meta-batch 8 --pretrain-trunk 0 --validate-every 0 --threads 1 --checkpoint-every 1e9 --seed 0 --iterations ${ITERATIONS_FLO:-60}"
)

printf '| trainer | ranks | meta-it/s | speedup | efficiency | communication share |\n'
printf '|---|---:|---:|---:|---:|---:|\n'
for name in mandril flo; do
  base=""
  for p in "${ranks[@]}"; do
    read -ra args <<<"${configs[$name]}"
    iterations=${args[-1]}
    start=$(date +%s.%N)
    line=$(mpirun --oversubscribe --bind-to none -np "$p" "$bin" -q "${args[@]}" --out "$work/$name-$p.pt" | tail -1)
    end=$(date +%s.%N)
    comm=$(sed -n 's/.*"communication_seconds": \([0-9.]*\).*/\1/p' <<<"$line")
    awk -v n="$name" -v p="$p" -v it="$iterations" -v s="$start" -v e="$end" -v c="$comm" -v base="$base" 'BEGIN {
      w = e - s; rate = it / w; if (base == "") base = rate;
      printf "| %s | %d | %.2f | %.2f | %.0f%% | %.1f%% |\n", n, p, rate, rate / base, 100 * rate / base / p, 100 * c / w }'
    if [[ -z $base ]]; then base=$(awk -v it="$iterations" -v s="$start" -v e="$end" 'BEGIN { print it / (e - s) }'); fi
  done
done
