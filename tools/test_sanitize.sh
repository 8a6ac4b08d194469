#!/usr/bin/env bash
# The library test suites again, built by Clang with AddressSanitizer, LeakSanitizer and UBSan
# (TWISTBENCH_SANITIZE) and libFuzzer coverage (TWISTBENCH_FUZZ): any memory error, leak or
# undefined behaviour fails the test it happens in. Then every fuzz target runs for
# $TWISTBENCH_FUZZ_SECONDS (tools/fuzz.sh, default 60 s each) in the same build. Runs after
# tools/test.sh (which installs the other packages); the build folder is $TWISTBENCH_ASAN_BUILD
# (default: build-asan/). The CLI, renderer and plot tests stay in the Release suite (OSMesa's
# llvmpipe is not built for the sanitizers).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${TWISTBENCH_ASAN_BUILD:-$root/build-asan}"
source "$root/tools/packages.sh"
twistbench_install clang-14 libclang-rt-14-dev
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release \
  -DTWISTBENCH_SANITIZE=ON -DTWISTBENCH_FUZZ=ON -DTWISTBENCH_BUILD_BENCHMARKS=OFF >/dev/null
# the test suites, and every fuzz target the build lists (tests/fuzz/CMakeLists.txt)
targets=(twistbench_controller_tests twistbench_sim_tests twistbench_study_tests twistbench_arcos_tests)
while read -r name _; do targets+=("twistbench_fuzz_$name"); done < "$build/fuzz_targets.txt"
cmake --build "$build" -j2 --target "${targets[@]}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
(
  cd "$build"
  # every test of the targets built here: the CLI-level tests (compare suite, Slurm, the
  # installed package, the generated docs, the README's tasks, the links, the format check, the
  # report pages in Chromium, whose run renders with
  # OSMesa), the physics-accuracy runs at 4 kHz (minutes under the sanitizers, and no new code
  # path) and the suites of the targets not built stay in the Release run
  ctest --output-on-failure -j2 --timeout 900 \
    -E '_NOT_BUILT$|^Defaults/PhysicsAccuracyTest[.]|^(CompareCiSuite|SlurmShardsMergeEqualUnsharded|ConsumerProjectFindsTheInstalledPackage|GeneratedDocsAreCurrent|DocsLinksResolve|SourcesAreClangFormatted|ReadmeTask_.*)$|^Report(WorkFolderIsEmptied|RunFolder|StudyFolder|OpensInChromium_.*|BrowserCheckFailsABrokenPage)$'
)
TWISTBENCH_FUZZ_BUILD="$build" bash "$root/tools/fuzz.sh"
