#!/usr/bin/env bash
# Runs a quick start of README.md exactly as the page shows it, in a fresh folder laid out like the
# repository root (data/ and the build folder linked in), and checks what it must produce.
#   tests/docs/quickstart_test.sh cli|python|cpp BUILD_DIR SOURCE_DIR
# cpp: installs the build into a fresh prefix ($HOME of the test), builds the page's CMakeLists.txt
# and main.cpp with find_package(intent) against it, and runs the result; then the installed CLI.
set -euo pipefail
kind=$1 build=$(cd "$2" && pwd) source=$(cd "$3" && pwd)
work=$(mktemp -d /tmp/intent-quickstart.XXXXXX)
trap 'rm -rf "$work"' EXIT
block() { "$source/scripts/readme_block.py" "$1" "$source/README.md"; }
root=$work/root
mkdir -p "$root/build"
ln -s "$source/data" "$root/data"
ln -s "$build" "$root/build/release"
cd "$root"
case $kind in
  cli)
    block cli >"$work/cli.sh"
    bash -euo pipefail "$work/cli.sh" >"$work/out.txt" 2>&1 || { cat "$work/out.txt"; exit 1; }
    cat "$work/out.txt"
    for f in world.json demos.json reward.json nav.json plan.json world.png demos.png reward.png plan.png; do
      test -s "out/quickstart/$f" || { echo "missing out/quickstart/$f"; exit 1; }
    done
    # The prior's reward reaches the goal: success well above chance under the true reward.
    grep '^{"evd"' "$work/out.txt" | python3 -c 'import json,sys; sys.exit(0 if json.load(sys.stdin)["success"] > 0.8 else 1)' ||
      { echo "score: expected a success above 0.8"; exit 1; }
    ;;
  python)
    block python >"$work/quickstart.py"
    out=$(PYTHONPATH="$root/build/release/python" /usr/bin/python3 "$work/quickstart.py")
    echo "$out"
    # The prior, MaxEnt IRL and the truth agree on the goal cell, and the plan is solved.
    read -r a b c < <(head -1 <<<"$out")
    [[ "$a" == "$c" && "$b" == "$c" ]] || { echo "expected the same goal cell three times"; exit 1; }
    [[ "$(sed -n 2p <<<"$out")" == True* ]] || { echo "expected a solved plan"; exit 1; }
    ;;
  cpp)
    export HOME=$work/home
    mkdir -p "$HOME" infer_reward
    block cpp-cmake >infer_reward/CMakeLists.txt
    block cpp-main >infer_reward/main.cpp
    block cpp-build >"$work/build.sh"
    out=$(bash -euo pipefail "$work/build.sh" 2>"$work/err.txt") || { cat "$work/err.txt"; exit 1; }
    echo "$out"
    test -f "$HOME/intent/lib/cmake/intent/intentConfig.cmake"
    test -f "$HOME/intent/include/intent/irl/soft_bellman.hpp"
    [[ "$(tail -1 <<<"$out")" == "highest reward at state 4" ]] || { echo "expected: highest reward at state 4"; exit 1; }
    "$HOME/intent/bin/intent" --version
    "$HOME/intent/bin/intent" model --help >/dev/null  # runs libexec/intent/intent-torch
    ;;
  *)
    echo "usage: quickstart_test.sh cli|python|cpp BUILD_DIR SOURCE_DIR" >&2
    exit 2
    ;;
esac
echo "quick start '$kind' passed"
