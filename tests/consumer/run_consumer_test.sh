#!/usr/bin/env bash
# The installed package from a user's side: `cmake --install` the build tree into a fresh
# prefix, build tests/consumer against it with find_package(twistbench), run it, and run the
# installed CLI (which finds its plot scripts beside itself).
# Usage: run_consumer_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build="$1"
work="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$work/build" -j2 >/dev/null
"$work/build/consumer" | tee "$work/consumer.txt"
grep -q "^status ok, 301 periods, RMS Lh_e " "$work/consumer.txt"
"$work/prefix/bin/twistbench" run "$work/prefix/share/twistbench/scenarios/paper_path.yaml" \
  --set duration_s=20 --out "$work/run" -q
test -s "$work/run/log.csv"
test -s "$work/run/metrics.json"
# a snapshot: the installed CLI finds the installed OSMesa module beside itself
"$work/prefix/bin/twistbench" run "$work/prefix/share/twistbench/scenarios/paper_path.yaml" \
  --set duration_s=15 --set snapshots.every_s=15 --no-plots --out "$work/snap" -q
test -s "$work/snap/snapshots/t000.0s_top.png"
# the plots come from the installed plot script, when matplotlib is there
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  ls "$work/run/plots/"*.png >/dev/null
fi
# the plugin built here, in a study beside the built-in laws, run by the installed CLI (found by
# its path); its runs equal those of the installed copy of the same law (found by its name)
data="$work/prefix/share/twistbench/scenarios"
cat > "$work/plugin_study.yaml" <<EOF
name: consumer_plugin
base: $data/paper_path_plugin.yaml
seed: 4
controllers: [stsmc, smc, plugin]
overrides: [duration_s=30, "controller.plugin.library=$work/build/my_pi_law.so"]
monte_carlo:
  samples: 2
  parameters:
    - {key: robot.initial_pose.theta_deg, distribution: uniform, min: 10, max: 30}
EOF
"$work/prefix/bin/twistbench" batch "$work/plugin_study.yaml" -j2 --out "$work/plugin_study" \
  2>/dev/null
test "$(grep -c ",plugin,.*,ok," "$work/plugin_study/results.csv")" = 2
"$work/prefix/bin/twistbench" run "$data/paper_path_plugin.yaml" --set duration_s=30 \
  --set controller.plugin.library="$work/build/my_pi_law.so" --no-plots --out "$work/own" -q
"$work/prefix/bin/twistbench" run "$data/paper_path_plugin.yaml" --set duration_s=30 \
  --no-plots --out "$work/installed" -q
cmp "$work/own/log.csv" "$work/installed/log.csv"
echo "consumer: 1 passed, 0 failed"
