#!/usr/bin/env bash
# clang-tidy's agreed checks (.clang-tidy) over the library, CLI and Python-module sources, with
# the compile commands of the Release build ($TWISTBENCH_BUILD, default build/, which
# tools/test.sh has configured). Any finding fails (exit 1).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TWISTBENCH_BUILD:-$root/build}"
tidy="${CLANG_TIDY:-clang-tidy-14}"
command -v "$tidy" >/dev/null || { echo "$tidy not found (apt-get install clang-tidy-14)" >&2; exit 2; }
[[ -f "$build/compile_commands.json" ]] || { echo "$build/compile_commands.json: configure the build first (tools/setup.sh)" >&2; exit 2; }
cd "$root"
mapfile -t files < <(git ls-files -- 'controller/*.cpp' 'sim/*.cpp' 'render/*.cpp' 'tools/*.cpp' 'python/*.cpp')
# two at a time, as the machine has two cores; each file's findings printed whole
printf '%s\0' "${files[@]}" | xargs -0 -n 1 -P 2 sh -c \
  'out=$("$0" --quiet -p "$1" "$2" 2>&1) || { printf "%s\n" "$out"; exit 1; }' "$tidy" "$build" \
  || { echo "clang-tidy: findings above (.clang-tidy)" >&2; exit 1; }
echo "clang-tidy: ${#files[@]} files, no findings"
