#!/bin/bash
# The meta-training variants tried on the Objectworld validation tasks (README.md): each run's own
# validation EVD (median over the set's 32 validation tasks, K = 4) decided; no test task was seen.
# Writes validation-sweep.log. Run from the repository root; about 12 minutes on 2 cores.
set -euo pipefail
I=${INTENT:-build/release/cli/intent}
WORK=${WORK:-$(mktemp -d)}
python3 scripts/objectworld-tasks.py "$WORK/tasks" --seed 0
run() {
  local name=$1; shift
  echo "$name $("$I" meta-train --task-set "$WORK/tasks" --model mlp --validate-every 100 --seed 0 --threads 1 "$@" \
    --out "$WORK/$name.pt" 2>/dev/null)"
}
export -f run; export I WORK
{
  for it in 500 2000 5000; do for lr in 0.03 0.1 0.3; do for h in 32 64; do
    echo "it${it}-lr${lr}-h${h} --iterations $it --inner-lr $lr --hidden $h"
  done; done; done
  echo "it2000-lr0.1-h32-steps3 --iterations 2000 --inner-lr 0.1 --hidden 32 --inner-steps 3"
  echo "it2000-lr0.1-h32-alpha --iterations 2000 --inner-lr 0.1 --hidden 32 --learn-alpha"
  echo "it2000-lr0.1-h32-k124 --iterations 2000 --inner-lr 0.1 --hidden 32 --support-demos 1,2,4"
  echo "it10000-lr0.03-h64 --iterations 10000 --inner-lr 0.03 --hidden 64"
  echo "it5000-lr0.01-h64 --iterations 5000 --inner-lr 0.01 --hidden 64"
} | xargs -P 2 -L 1 bash -c 'run "$@"' _ | tee data/benchmarks/objectworld/validation-sweep.log
