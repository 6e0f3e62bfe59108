#!/usr/bin/env bash
# Runs every libFuzzer target (fuzz/) for a set time each, two at a time, and
# fails if any of them finds a crash, a leak, a hang (> 10 s on one input), a
# sanitizer report or a runaway allocation (> 2 GB).
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET ...]     (default 60, all)
#   FUZZ_JOBS=1 scripts/fuzz.sh 600                       (targets at a time; default nproc)
#
# Builds the fuzz preset (clang 14) first. Corpora grow in build/fuzz/corpus/
# across runs and start from fuzz/seeds/ plus every file of data/ in the
# target's format; whatever crashes is saved in build/fuzz/artifacts/, and
# belongs in fuzz/regressions/<target>/ with a test in
# tests/worlds/fuzz_regression_test.cpp.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:-60}
shift || true
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then targets=(mdp demos world reward scene model_metadata image); fi

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

build=build/fuzz
mkdir -p "$build/artifacts" "$build/logs"

# Seeds of a target: its own, then data/ files by format (JSON) or kind.
seed_corpus() {
  local name=$1 dir=$build/corpus/$1
  mkdir -p "$dir"
  local seeds
  for seeds in fuzz/seeds/"$name" fuzz/regressions/"$name"; do
    if [[ -d $seeds ]]; then cp -n "$seeds"/* "$dir"/; fi
  done
  local format=""
  case $name in
    mdp | demos | world | reward | scene) format="intent.$name" ;;
  esac
  if [[ -n $format ]]; then
    { grep -rlE "\"format\": *\"$format\"" data --include='*.json' || true; } | while read -r f; do
      cp -n "$f" "$dir/data-$(echo "$f" | tr '/' '_')"
    done
  elif [[ $name == image ]]; then
    # The first 40 in a fixed order; not `find | head`, whose SIGPIPE fails the pipeline under pipefail.
    local pngs
    mapfile -t pngs < <(find data -name '*.png' -size -64k | sort)
    for f in "${pngs[@]:0:40}"; do cp -n "$f" "$dir/data-$(echo "$f" | tr '/' '_')"; done
  fi
}

run_target() {
  local name=$1 log=$build/logs/$1.log
  seed_corpus "$name"
  local dict=()
  if [[ $name != image ]]; then dict=(-dict=fuzz/json.dict); fi
  if "$build/fuzz/fuzz_$name" "$build/corpus/$name" "${dict[@]}" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 -artifact_prefix="$build/artifacts/$name-" >"$log" 2>&1; then
    local execs
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}')
    printf '%-16s ok      %12s executions in %ss\n' "$name" "$execs" "$seconds"
  else
    printf '%-16s FAILED  (log: %s)\n' "$name" "$log"
    grep -E 'ERROR|SUMMARY|Test unit written' "$log" | head -5
    return 1
  fi
}

jobs=${FUZZ_JOBS:-$(nproc)}
echo "fuzz: ${#targets[@]} targets, ${seconds}s each, $jobs at a time"
status=0
pids=()
names=()
for name in "${targets[@]}"; do
  run_target "$name" &
  pids+=($!)
  names+=("$name")
  if [[ ${#pids[@]} -ge $jobs ]]; then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
  fi
done
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit $status
