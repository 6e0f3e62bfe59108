#!/usr/bin/env bash
# Fault injection for intent's long jobs (DESIGN: checkpoints; README:
# Guarantees). Each job is killed with SIGKILL at a random point, TRIALS times,
# and resumed with --resume; the result must equal an uninterrupted run bit
# for bit, every output that exists must be whole, and no temporary file may
# be left. Then a checkpoint is resumed onto a full disk and into a read-only
# directory: one clear error (exit 2), and the checkpoint unchanged.
#
#   scripts/fault-injection.sh [INTENT_BINARY]      (default build/release/cli/intent)
#   TRIALS=10 SEED=1 scripts/fault-injection.sh     (kill points come from SEED)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-build/release/cli/intent}")
trials=${TRIALS:-10}
RANDOM=${SEED:-1}
work=$(mktemp -d /tmp/intent-faults.XXXXXX)
chmod 755 "$work"
trap 'umount "$work/full" 2>/dev/null || true; rm -rf "$work"' EXIT
failures=0

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

digest() { "$bin" model info "$1" | sed -n 's/^ "digest": "\(.*\)",\{0,1\}$/\1/p'; }

# What a finished job leaves that must match the uninterrupted run.
fingerprint() {
  local kind=$1 out=$2
  case $kind in
    model) echo "$(digest "$out") $(cat "$out.curves.csv" | md5sum)" ;;
    eval) cat "$out/results.csv" "$out/summary.md" | md5sum ;;
  esac
}

# Every file of `dir` is whole: archives load; and, unless `killed` (a killed
# process cannot remove what it was writing), no temporaries are left.
check_outputs_whole() {
  local dir=$1 killed=${2:-} f
  for f in "$dir"/*; do
    [[ -e $f ]] || continue
    case $f in
      *.tmp-*) [[ -n $killed ]] || fail "temporary file left behind: $f" ;;
      *.pt | *.ckpt) "$bin" model info "$f" >/dev/null 2>&1 || fail "half-written archive: $f" ;;
    esac
  done
}

# kill_and_resume NAME KIND OUT SECONDS COMMAND...: TRIALS kills at random
# points within SECONDS (the uninterrupted run's duration), each resumed.
kill_and_resume() {
  local name=$1 kind=$2 out=$3 seconds=$4
  shift 4
  local trial killed=0 reference
  reference=$(fingerprint "$kind" "$out")
  for ((trial = 1; trial <= trials; trial++)); do
    rm -rf "$out" "$out".*
    [[ $kind == eval ]] && mkdir -p "$out"
    # A kill point in (5%, 95%) of the run, in milliseconds.
    local ms=$(((seconds * 1000 * (5 + RANDOM % 90)) / 100))
    "$@" >/dev/null 2>&1 &
    local pid=$!
    sleep "$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))"
    if kill -KILL "$pid" 2>/dev/null; then killed=$((killed + 1)); fi
    wait "$pid" 2>/dev/null || true
    check_outputs_whole "$(dirname "$out")" killed
    [[ $kind == eval ]] && check_outputs_whole "$out" killed
    if ! "$@" --resume >"$work/resume.log" 2>&1; then
      fail "$name trial $trial: --resume failed: $(tail -1 "$work/resume.log")"
      continue
    fi
    check_outputs_whole "$(dirname "$out")"
    [[ $kind == eval ]] && check_outputs_whole "$out"
    [[ $(fingerprint "$kind" "$out") == "$reference" ]] || fail "$name trial $trial (killed at ${ms} ms): differs from the uninterrupted run"
  done
  echo "$name: $trials trials ($killed killed mid-run), resumed runs identical to the uninterrupted one"
}

# A timed uninterrupted run; prints its whole seconds (at least 1).
timed() {
  local start=$SECONDS
  "$@" >/dev/null 2>&1 || { echo "reference run failed: $*" >&2; exit 1; }
  echo $((SECONDS - start > 0 ? SECONDS - start : 1))
}

mkdir -p "$work/m" "$work/s" "$work/g" "$work/a" "$work/i" "$work/e"
meta=("$bin" -q meta-train --family grid --model mlp --hidden 16 --iterations 400 --meta-batch 4 --inner-lr 0.5
  --validate-every 0 --seed 2 --checkpoint-every 0.05 --out "$work/m/prior.pt")
# A task set (the hand-made example): the set's tasks in place of a stream, validation on its own.
from_set=("$bin" -q meta-train --task-set examples/task-set --iterations 2000 --meta-batch 4 --validate-every 200
  --seed 2 --checkpoint-every 0.05 --out "$work/s/prior.pt")
goal=("$bin" -q goal meta-train --family tabletop --iterations 40 --pretrain-trunk 60 --meta-batch 2 --shots 1 --query 1 --channels 4
  --hidden 4 --validate-every 0 --seed 3 --checkpoint-every 0.05 --out "$work/g/goal.pt")
# The anchored head from a given trunk: its background means are set before the first checkpoint.
anchored=("$bin" -q goal meta-train --head anchored --trunk data/goals/posterior.pt --iterations 60 --meta-batch 2
  --shots 2 --query 2 --validate-every 0 --seed 5 --checkpoint-every 0.05 --out "$work/a/goal.pt")
# An image set (the hand-made example): its pictures in place of tabletop scenes, with trunk pretraining.
images=("$bin" -q goal meta-train --image-set examples/image-set --image-px 32 --iterations 300 --pretrain-trunk 100
  --meta-batch 4 --shots 1,5 --query 6 --dihedral-concepts --pooled --seed 4 --checkpoint-every 0.05
  --out "$work/i/goal.pt")
evaluate=("$bin" -q eval irl --prior data/priors/sprite.pt --methods mandril,linear --shots 1,2 --tasks 6 --seed 4
  --out "$work/e/eval")

t=$(timed "${meta[@]}")
kill_and_resume "meta-train" model "$work/m/prior.pt" "$t" "${meta[@]}"
t=$(timed "${from_set[@]}")
kill_and_resume "meta-train --task-set" model "$work/s/prior.pt" "$t" "${from_set[@]}"
t=$(timed "${goal[@]}")
kill_and_resume "goal meta-train" model "$work/g/goal.pt" "$t" "${goal[@]}"
t=$(timed "${anchored[@]}")
kill_and_resume "goal meta-train --head anchored" model "$work/a/goal.pt" "$t" "${anchored[@]}"
t=$(timed "${images[@]}")
kill_and_resume "goal meta-train --image-set" model "$work/i/goal.pt" "$t" "${images[@]}"
t=$(timed "${evaluate[@]}")
kill_and_resume "eval irl" eval "$work/e/eval" "$t" "${evaluate[@]}"

# A checkpoint to continue from, in a directory that cannot take the next one.
"${meta[@]}" >/dev/null 2>&1
checkpoint=$work/m/prior.pt.ckpt
more=("${meta[@]}")
more[10]=800  # --iterations: continue past the checkpoint, so a new one must be written

expect_clear_error() {
  local what=$1 ckpt=$2 before=$3
  shift 3
  local code=0
  "$@" >"$work/err.log" 2>&1 || code=$?
  if [[ $code -ne 2 ]]; then
    fail "$what: exit $code, expected 2: $(tail -2 "$work/err.log")"
  elif [[ $(grep -c 'intent: error:' "$work/err.log") -ne 1 ]]; then
    fail "$what: expected one error line: $(cat "$work/err.log")"
  fi
  cmp -s "$ckpt" "$before" || fail "$what: the checkpoint changed"
  check_outputs_whole "$(dirname "$ckpt")"
  echo "$what: $(grep -m 1 'intent: error:' "$work/err.log")"
}

# Full disk: a tmpfs just big enough for the checkpoint (root), else a file-size limit.
mkdir -p "$work/full"
cp "$checkpoint" "$work/ckpt.orig"
size=$(stat -c %s "$checkpoint")
if mount -t tmpfs -o size=$(((size / 4096 + 2) * 4096)) tmpfs "$work/full" 2>/dev/null; then
  how="tmpfs of $(((size / 4096 + 2) * 4))k"
  cp "$checkpoint" "$work/full/prior.pt.ckpt"
  full=("${more[@]}")
  full[${#full[@]} - 1]=$work/full/prior.pt
  expect_clear_error "full disk ($how)" "$work/full/prior.pt.ckpt" "$work/ckpt.orig" "${full[@]}" --resume
  umount "$work/full"
else
  cp "$checkpoint" "$work/full/prior.pt.ckpt"
  full=("${more[@]}")
  full[${#full[@]} - 1]=$work/full/prior.pt
  trap '' XFSZ  # writes past the limit fail with EFBIG instead of killing the process
  expect_clear_error "full disk (file-size limit)" "$work/full/prior.pt.ckpt" "$work/ckpt.orig" \
    bash -c 'ulimit -f '$((size / 2048))'; exec "$@"' _ "${full[@]}" --resume
fi

# Read-only output directory (as root, permissions do not bind: run as nobody).
mkdir -p "$work/ro"
cp "$checkpoint" "$work/ro/prior.pt.ckpt"
chmod 644 "$work/ro/prior.pt.ckpt"
chmod 555 "$work/ro"
ro=("${more[@]}")
ro[${#ro[@]} - 1]=$work/ro/prior.pt
as_user=()
if [[ $(id -u) -eq 0 ]]; then
  as_user=(setpriv --reuid=nobody --regid=nogroup --clear-groups)
  # nobody may not reach the build directory (a clone under /root): a copy it
  # can, with the intent-torch it hands meta-train to.
  cp "$bin" "$work/intent"
  cp "$(dirname "$bin")/intent-torch" "$work/intent-torch"
  chmod 755 "$work/intent" "$work/intent-torch"
  ro[0]=$work/intent
fi
expect_clear_error "read-only directory" "$work/ro/prior.pt.ckpt" "$work/ckpt.orig" "${as_user[@]}" "${ro[@]}" --resume

if [[ $failures -gt 0 ]]; then
  echo "fault injection: $failures failures"
  exit 1
fi
echo "fault injection: all passed"
