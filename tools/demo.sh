#!/usr/bin/env bash
# The main job: set up, build, and run the bundled paper scenario (STSMC on the paper's path).
# Usage: tools/demo.sh [extra `twistbench run` options, e.g. --set controller.type=smc]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh" >/dev/null
cd "$TWISTBENCH_ROOT"
exec "$TWISTBENCH_BUILD/tools/twistbench" run scenarios/paper_path.yaml "$@"
