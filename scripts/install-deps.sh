#!/usr/bin/env bash
# Installs the Debian packages intent builds against, and only those that are
# missing. Safe to run any number of times; a no-op once everything is there.
#
#   scripts/install-deps.sh          install what is missing
#   scripts/install-deps.sh --check  exit 1 (listing them) if any are missing
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build ccache pkg-config
  # numerics, images, formats, CLI, logging
  libeigen3-dev libopencv-dev libpng-dev nlohmann-json3-dev libcli11-dev libspdlog-dev
  # collision checking and sampling-based planning (OMPL 1.5.2 needs boost + ode)
  libfcl-dev libompl-dev libboost-serialization-dev libboost-filesystem-dev
  libboost-system-dev libboost-program-options-dev libode-dev
  # trajectory optimisation
  coinor-libipopt-dev
  # learned models (LibTorch C++ API, CPU); an optimised BLAS for its matrix
  # products (Debian's default is the netlib reference implementation)
  libtorch-dev libopenblas0-openmp
  # distributed meta-training (mpirun -np P intent meta-train ...)
  libopenmpi-dev openmpi-bin
  # the Python package (pybind11 modules; numpy, scipy.sparse input; pytest; schema checks;
  # property-based tests of every binding's arguments)
  python3-dev pybind11-dev python3-numpy python3-scipy python3-pytest python3-jsonschema python3-hypothesis python3-sphinx
  # the digits benchmark's source (scripts/digits-image-set.py: the UCI digits scikit-learn ships)
  python3-sklearn
  # tests and benchmarks; the API reference (make docs)
  libgtest-dev libgmock-dev libbenchmark-dev doxygen
  # fuzzing the readers (make fuzz): clang with libFuzzer and the sanitizer runtimes; the format check
  clang-14 libclang-rt-14-dev libfuzzer-14-dev clang-format
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi
if [[ "${1:-}" == "--check" ]]; then
  echo "missing packages: ${missing[*]}" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
