#!/usr/bin/env bash
# Set up, build, and run the whole test suite through ctest.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
cd "$TWISTBENCH_BUILD"
ctest --output-on-failure -j2 --timeout 600
