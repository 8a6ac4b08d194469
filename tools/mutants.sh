#!/usr/bin/env bash
# Shows that the tests which once could not fail now can: each mutation breaks, in a scratch copy
# of the committed tree (git archive HEAD), the one line a test guards; the test must then fail,
# at the check that guards it. Prints one line per mutation and exits 1 when a test survives.
# Usage: tools/mutants.sh   (scratch folder: $TWISTBENCH_MUTANTS_DIR, default /tmp/twistbench-mutants)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${TWISTBENCH_MUTANTS_DIR:-/tmp/twistbench-mutants}"
# a fresh build each time: the archive's files carry the commit's times, which make would take
# for older than the objects of an earlier run
rm -rf "$work/src" "$work/build"
mkdir -p "$work/src"
git -C "$root" archive HEAD | tar -x -C "$work/src"
cmake -S "$work/src" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DTWISTBENCH_BUILD_BENCHMARKS=OFF >/dev/null

# file | the line as it is (a fixed string) | the line mutated | test binary | gtest filter |
# text the failure must show (the guarding check)
mutations=(
  "controller/laws/stsmc.cpp|return -k_[0] * Sign(s) * std::sqrt(std::abs(s)) - k_[1] * s + sigma_[i];|return 0.0 * sigma_[i];|twistbench_controller_tests|ControlLawTest.SuperTwistingIsEquationsTwelveAndThirteen|law->Output(1, s)"
  "controller/laws/stsmc.cpp|return -k_[0] * Sign(s) * std::sqrt(std::abs(s)) - k_[1] * s + sigma_[i];|return -k_[0] * s - k_[1] * s + sigma_[i];|twistbench_controller_tests|ControlLawTest.SuperTwistingIsEquationsTwelveAndThirteen|law->Output(1, s)"
  "controller/odometry.cpp|const double ds = 0.5 * r * (d_right + d_left);|const double ds = 0.51 * r * (d_right + d_left);|twistbench_sim_tests|BulletRunTest.StsmcTracksPaperPathOnBullet|odometry_error"
  "sim/bullet/bullet_robot.cpp|caster->setRollingFriction(m.caster_rolling_friction_m);|caster->setRollingFriction(m.caster_rolling_friction_m); caster->setAngularFactor(btVector3(0, 0, 0));|twistbench_sim_tests|Engines/EngineRobotTest.CasterNeverBlocksATurn/bullet|sum / 1000.0"
  "sim/plant/drive_train.cpp|std::clamp((applied_v - kt_ * motor_speed) / resistance_ohm_, -limit_a,|std::max((applied_v - kt_ * motor_speed) / resistance_ohm_, -limit_a - 0.0 *|twistbench_sim_tests|WheelDriveTest.TorqueSaturatesAtTheCurrentLimit|38.3 * 0.025 * 2.0"
)

survived=0
for m in "${mutations[@]}"; do
  IFS='|' read -r file before after binary filter guard <<<"$m"
  path="$work/src/$file"
  cp "$path" "$path.orig"
  BEFORE="$before" AFTER="$after" python3 - "$path" <<'EOF'
import os, sys
p = sys.argv[1]
s = open(p).read()
before, after = os.environ["BEFORE"], os.environ["AFTER"]
if s.count(before) != 1:
    sys.exit(f"{p}: the line to mutate is not there once: {before}")
open(p, "w").write(s.replace(before, after))
EOF
  cmake --build "$work/build" -j2 --target "$binary" >"$work/build.log" 2>&1 ||
    { echo "mutants: $file does not build once mutated ($work/build.log)" >&2; exit 2; }
  set +e
  output="$("$work/build/tests/$binary" --gtest_filter="$filter" 2>&1)"
  status=$?
  set -e
  mv "$path.orig" "$path"
  touch "$path"  # newer than the mutant's object, so the next build recompiles it
  if [ $status -ne 0 ] && grep -qF -- "$guard" <<<"$output"; then
    echo "killed:   $filter fails at '$guard' when $file has: $after"
  else
    echo "SURVIVED: $filter passes (or fails elsewhere) when $file has: $after"
    survived=$((survived + 1))
  fi
done
# the unmutated tree passes the same tests
cmake --build "$work/build" -j2 --target twistbench_controller_tests twistbench_sim_tests >"$work/build.log" 2>&1
"$work/build/tests/twistbench_controller_tests" --gtest_filter='ControlLawTest.*' >/dev/null
"$work/build/tests/twistbench_sim_tests" --gtest_filter='BulletRunTest.StsmcTracksPaperPathOnBullet:Engines/EngineRobotTest.CasterNeverBlocksATurn/bullet:WheelDriveTest.TorqueSaturatesAtTheCurrentLimit' >/dev/null
echo "mutants: the unmutated tree passes them all; $survived survived"
[ $survived -eq 0 ]
