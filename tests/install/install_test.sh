#!/usr/bin/env bash
# cmake --install of the build tree into a fresh prefix, then a project outside
# the tree (tests/install/consumer) found against it with find_package(intent),
# built, and run on the shipped corridor example: the inferred reward must be
# highest on the charger (state 4), and the installed CLI must run from there,
# intent-torch included (found in libexec/intent/).
#   tests/install/install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d /tmp/intent-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/lib/cmake/intent/intentConfig.cmake"
test -f "$work/prefix/include/intent/irl/soft_bellman.hpp"
cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" >"$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
out=$("$work/consumer/consumer" "$source/data/examples/corridor.mdp.json" "$source/data/examples/corridor-demos.json")
echo "$out"
[[ "$out" == "highest reward at state 4" ]]
"$work/prefix/bin/intent" --version
"$work/prefix/bin/intent" model --help >/dev/null  # runs libexec/intent/intent-torch
echo "install test passed"
