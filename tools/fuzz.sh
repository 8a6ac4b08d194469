#!/usr/bin/env bash
# Runs every fuzz target (tests/fuzz/) with libFuzzer for $TWISTBENCH_FUZZ_SECONDS each (default
# 60), under ASan and UBSan, starting from its seed corpus (the bundled files). Fails when a
# target crashes, leaks, hangs past $TWISTBENCH_FUZZ_TIMEOUT_S (default 180 s: above the slowest
# inputs the loader accepts under the sanitizers; the largest study, 100,000 runs, takes about
# 12 s to load in Release, and a planned path of 280,000 samples limited by alpha_max takes
# about 60 s here, 1.3 s in Release) on one input or
# goes past 2 GB: the input is kept in $build/fuzz-crashes/<target>/ and its path printed;
# copy it into tests/fuzz/regressions/<target>/ once fixed.
# Usage: tools/fuzz.sh [target...]   (default: all; the build folder is $TWISTBENCH_FUZZ_BUILD,
# default build-asan/, the same Clang build tools/test_sanitize.sh makes)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TWISTBENCH_FUZZ_BUILD:-$root/build-asan}"
seconds="${TWISTBENCH_FUZZ_SECONDS:-60}"
timeout_s="${TWISTBENCH_FUZZ_TIMEOUT_S:-180}"
source "$root/tools/packages.sh"
twistbench_install clang-14 libclang-rt-14-dev

if [ ! -f "$build/CMakeCache.txt" ] || ! grep -q '^TWISTBENCH_FUZZ:BOOL=ON' "$build/CMakeCache.txt"; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
    -DTWISTBENCH_SANITIZE=ON -DTWISTBENCH_FUZZ=ON -DTWISTBENCH_BUILD_BENCHMARKS=OFF >/dev/null
fi
mapfile -t lines < "$build/fuzz_targets.txt"
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for line in "${lines[@]}"; do targets+=("${line%% *}"); done
fi
cmake --build "$build" -j2 --target "${targets[@]/#/twistbench_fuzz_}"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
failed=()
for target in "${targets[@]}"; do
  seeds=""
  for line in "${lines[@]}"; do [ "${line%% *}" = "$target" ] && seeds="${line#* }"; done
  [ -n "$seeds" ] || { echo "fuzz: no target $target" >&2; exit 2; }
  corpus="$build/fuzz-corpus/$target"
  crashes="$build/fuzz-crashes/$target"
  mkdir -p "$corpus" "$crashes"
  echo "fuzz: $target for ${seconds} s (seeds: $seeds)"
  # the first folder collects new inputs; the seed folders and the regressions are read only
  # shellcheck disable=SC2086
  if ! "$build/tests/fuzz/twistbench_fuzz_$target" -max_total_time="$seconds" \
       -timeout="$timeout_s" -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
       -artifact_prefix="$crashes/" "$corpus" $seeds "$root/tests/fuzz/regressions/$target" \
       > "$build/fuzz-$target.log" 2>&1; then
    echo "fuzz: $target FAILED; the input is in $crashes/ ($build/fuzz-$target.log):" >&2
    grep -E 'ERROR|SUMMARY|Test unit written' "$build/fuzz-$target.log" | head -5 >&2
    failed+=("$target")
  else
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "$build/fuzz-$target.log" |
      tr '\n' ' ' | sed "s/^/fuzz: $target ok: /;s/$/\n/"
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: crashes in ${failed[*]}" >&2; exit 1; }
