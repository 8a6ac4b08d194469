#!/usr/bin/env bash
# twistbench_install PACKAGE...: installs the Debian packages among them that are missing
# (apt-get, as root or through sudo); a machine that has them all needs no network and no root.
# Sourced by tools/setup.sh and tools/test_sanitize.sh.
twistbench_install() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "twistbench setup: installing ${missing[*]}"
  local sudo_cmd=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "twistbench setup: need root to install ${missing[*]}" >&2; return 1; }
    sudo_cmd=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}
