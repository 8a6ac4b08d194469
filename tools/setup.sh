#!/usr/bin/env bash
# Installs the Debian packages twistbench needs (when missing), then configures and builds it.
# Sourced by tools/demo.sh and tools/test.sh; usable alone. The build folder is $TWISTBENCH_BUILD (default: build/).
set -euo pipefail

TWISTBENCH_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TWISTBENCH_BUILD="${TWISTBENCH_BUILD:-$TWISTBENCH_ROOT/build}"

packages=(
  cmake make g++ pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libbenchmark-dev libbullet-dev libnlopt-cxx-dev libmujoco-dev libqhull-dev
  libboost-math-dev
  libosmesa6-dev libassimp-dev libpng-dev python3-matplotlib python3-numpy
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-pandas
)

source "$TWISTBENCH_ROOT/tools/packages.sh"
twistbench_install "${packages[@]}"

# shellcheck disable=SC2086  # TWISTBENCH_CMAKE_ARGS: words, e.g. -DTWISTBENCH_WERROR=ON (tools/test.sh)
cmake -S "$TWISTBENCH_ROOT" -B "$TWISTBENCH_BUILD" -DCMAKE_BUILD_TYPE=Release ${TWISTBENCH_CMAKE_ARGS:-} >/dev/null
cmake --build "$TWISTBENCH_BUILD" -j2
