#!/usr/bin/env bash
# clang-format over the tree's C++ (.clang-format): rewrites the files, or with --check lists the
# ones that differ and exits 1. The CMake templates (*.in) are not C++ until configured.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
format="${CLANG_FORMAT:-clang-format-14}"
check=0
if [[ "${1:-}" == "--check" ]]; then check=1; fi
command -v "$format" >/dev/null || { echo "$format not found (apt-get install clang-format-14)" >&2; exit 2; }
cd "$root"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp')
else
  mapfile -t files < <(find controller sim render tools tests python -name '*.cpp' -o -name '*.hpp' | sort)
fi
if (( check == 0 )); then
  "$format" -i "${files[@]}"
  exit 0
fi
differ=()
for f in "${files[@]}"; do
  if ! "$format" --dry-run --Werror "$f" >/dev/null 2>&1; then differ+=("$f"); fi
done
if (( ${#differ[@]} > 0 )); then
  echo "not clang-formatted (run tools/format.sh):" >&2
  printf '  %s\n' "${differ[@]}" >&2
  exit 1
fi
echo "${#files[@]} files clang-formatted"
