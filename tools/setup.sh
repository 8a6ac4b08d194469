#!/usr/bin/env bash
# Installs the Debian packages twistbench needs (when missing), then configures and builds it.
# Sourced by tools/demo.sh and tools/test.sh; usable alone. The build folder is $TWISTBENCH_BUILD (default: build/).
set -euo pipefail

TWISTBENCH_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
TWISTBENCH_BUILD="${TWISTBENCH_BUILD:-$TWISTBENCH_ROOT/build}"

packages=(
  cmake make g++ pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libbenchmark-dev libbullet-dev
  libosmesa6-dev libassimp-dev libpng-dev python3-matplotlib python3-numpy
)

# install only what is missing, so a ready machine needs no network and no root
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "twistbench setup: installing ${missing[*]}"
  sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "twistbench setup: need root to install ${missing[*]}" >&2; exit 1; }
    sudo_cmd=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

cmake -S "$TWISTBENCH_ROOT" -B "$TWISTBENCH_BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$TWISTBENCH_BUILD" -j2
