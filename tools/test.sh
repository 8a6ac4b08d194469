#!/usr/bin/env bash
# Set up, build, and run the whole test suite through ctest.
set -euo pipefail
# the test build treats a warning as an error
export TWISTBENCH_CMAKE_ARGS="${TWISTBENCH_CMAKE_ARGS:-} -DTWISTBENCH_WERROR=ON"
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
# the report's pages are checked in a real browser (tests/tools/report_browser_check.py)
twistbench_install chromium fonts-liberation clang-format-14 clang-tidy-14
cd "$TWISTBENCH_BUILD"
ctest --output-on-failure -j2 --timeout 600
