#include "sim/run/runner.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/recorder.hpp"

namespace twistbench {
namespace {

// a scenario text, loaded as if it were a file in scenarios/ (so the model path resolves)
Scenario Load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return testing::LoadAsBundledScenario(yaml, overrides);
}

// straight 10 s, then a left arc, then straight: the virtual robot starts at the origin; the
// paper's ideal unicycle (no firmware)
const char* kProfile = R"(
name: profile
duration_s: 60
robot: {backend: kinematic, model: ../models/pioneer3dx.yaml, firmware: ideal,
        initial_pose: {x_m: -0.9, y_m: -0.5, theta_deg: 15}}
reference:
  type: velocity_profile
  initial_pose: {x_m: 0, y_m: 0, theta_deg: 0}
  knots: [[0, 0.3, 0], [10, 0.3, 0], [10, 0.3, 0.2], [25, 0.3, 0.2], [25, 0.3, 0]]
controller: {type: stsmc}
)";

const char* kPaper = R"(
name: paper
duration_s: 1
robot: {backend: kinematic, model: ../models/pioneer3dx.yaml}
reference: {type: velocity_profile, knots: [[0, 0, 0]]}
controller: {type: stsmc}
)";

double MaxAbsAfter(const RunResult& r, int channel, double t0) {
  double m = 0.0;
  for (const LogRow& row : r.rows) {
    if (row.t_s >= t0) m = std::max(m, std::abs(row.true_error.e(channel)));
  }
  return m;
}

// STSMC with the paper's gains on a velocity profile with steps in w: the formation error
// starts at ~0.45 m and decays with the ke time constants (0.8 s, 2.9 s) plus the slow reaching
// of s under the small k1, k2; the w steps at 10 s and 25 s kick it again. 15 s after the last
// step (over 5 of the slower time constants) the error is within 1 mm and 1 mrad (observed
// 0.1 mm and 0.16 mrad: a tenfold margin).
TEST(RunnerTest, StsmcConvergesOnVelocityProfile) {
  const Scenario sc = Load(kProfile);
  const RunResult r = RunScenario(sc);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_EQ(r.rows.size(), 601u);
  EXPECT_GT(std::abs(r.rows.front().control.error.e(0)), 0.3);
  EXPECT_LT(MaxAbsAfter(r, 0, 40.0), 1e-3);
  EXPECT_LT(MaxAbsAfter(r, 1, 40.0), 1e-3);
}

// the sampled sign law keeps |s| within about K Ts = 0.01 and e with it: 1 cm and 1 deg
// (observed 6 mm and 0.7 deg)
TEST(RunnerTest, SmcConvergesOnVelocityProfile) {
  const Scenario sc = Load(kProfile, {"controller.type=smc"});
  const RunResult r = RunScenario(sc);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  EXPECT_GT(std::abs(r.rows.front().control.error.e(0)), 0.3);
  EXPECT_LT(MaxAbsAfter(r, 0, 40.0), 0.01);
  EXPECT_LT(MaxAbsAfter(r, 1, 40.0), DegToRad(1.0));
}

// the bundled paper scenario in the paper's idealised case (paper_path_ideal.yaml: the ideal
// unicycle, no firmware; waypoints, sharp turns, Ts = 0.1 s): once the reaching phase is
// over (t >= 10 s) the zero-order hold through the corners, where w_d changes within a few
// periods, dominates the error. Observed max: STSMC 2.7 cm / 0.043 rad, SMC 1.5 cm / 0.026 rad,
// so 5 cm and 0.08 rad bound both with about a twofold margin; the RMS is a few mm.
class PaperPathTest : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperPathTest, TracksTheWaypointPathAfterReaching) {
  LoadResult loaded =
      LoadScenario(std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path_ideal.yaml",
                   {std::string("controller.type=") + GetParam()});
  ASSERT_TRUE(loaded.scenario.has_value());
  const RunResult r = RunScenario(*loaded.scenario);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  EXPECT_GT(std::abs(r.rows.front().control.error.e(0)), 0.3);
  EXPECT_LT(MaxAbsAfter(r, 0, 10.0), 0.05);
  EXPECT_LT(MaxAbsAfter(r, 1, 10.0), 0.08);
  EXPECT_LT(r.metrics.channel[0].rms, 0.01);
  EXPECT_LT(r.metrics.channel[1].rms, 0.03);
}

INSTANTIATE_TEST_SUITE_P(Controllers, PaperPathTest, ::testing::Values("stsmc", "smc"));

// the sampled sign law switches every period once on the surface; super twisting does not
TEST(RunnerTest, SmcChattersMoreThanStsmc) {
  const RunResult st = RunScenario(Load(kProfile));
  const RunResult smc = RunScenario(Load(kProfile, {"controller.type=smc"}));
  EXPECT_GT(smc.metrics.tv_w_cmd_radps_per_s, 2.0 * st.metrics.tv_w_cmd_radps_per_s);
  EXPECT_GT(smc.metrics.tv_v_cmd_mps_per_s, 2.0 * st.metrics.tv_v_cmd_mps_per_s);
  EXPECT_GT(smc.metrics.channel[1].s_sign_changes_per_s,
            st.metrics.channel[1].s_sign_changes_per_s);
}

TEST(RunnerTest, PeriodsAndTimesComeFromTheScenario) {
  const RunResult r = RunScenario(Load(kPaper, {"controller.period_s=0.05", "duration_s=1"}));
  ASSERT_EQ(r.rows.size(), 21u);
  EXPECT_DOUBLE_EQ(r.rows[20].t_s, 1.0);
  EXPECT_DOUBLE_EQ(r.rows[7].t_s, 7 * 0.05);
}

// the command is held between periods: the robot moves by exactly the arc of the held twist
TEST(RunnerTest, ZeroOrderHoldBetweenPeriods) {
  const Scenario sc = Load(kProfile, {"duration_s=0.2"});
  const RunResult r = RunScenario(sc);
  ASSERT_EQ(r.rows.size(), 3u);
  const Twist2 held = TwistFromWheelSpeeds(r.rows[0].control.wheels, sc.robot.model.geometry);
  EXPECT_NEAR(r.rows[1].true_pose.theta_rad - r.rows[0].true_pose.theta_rad, held.w_radps * 0.1,
              1e-12);
  EXPECT_NEAR(r.rows[1].robot_twist.v_mps, held.v_mps, 1e-12);
}

TEST(RunnerTest, TwoRunsGiveIdenticalLogs) {
  const Scenario sc = Load(kProfile);
  EXPECT_EQ(FormatLogCsv(RunScenario(sc)), FormatLogCsv(RunScenario(sc)));
}

// a study's runs share the paths they plan: the same waypoints and limits give one plan, and a
// run from the shared plan writes the same bytes as one that planned its own
TEST(ReferenceCacheTest, RunsOfOnePathShareOnePlanAndGiveTheSameBytes) {
  const char* path = R"(
name: path
duration_s: 20
robot: {backend: kinematic, model: ../models/pioneer3dx.yaml,
        initial_pose: {x_m: -0.5, y_m: -0.4, theta_deg: 10}}
reference: {type: waypoints, waypoints_m: [[0, 0], [3, 0], [4, 2]], alpha_max_radps2: 0.5}
controller: {type: stsmc}
)";
  ReferenceCache cache;
  const Scenario a = Load(path);
  const Scenario smc = Load(path, {"controller.type=smc", "robot.initial_pose.y_m=-0.2"});
  const Scenario slower = Load(path, {"reference.v_max_mps=0.3"});
  const Scenario moved = Load(path, {"reference.waypoints_m[2][1]=2.5"});
  const std::string alone = FormatLogCsv(RunScenario(a));
  EXPECT_EQ(FormatLogCsv(RunScenario(a, cache)), alone);
  EXPECT_EQ(FormatLogCsv(RunScenario(a, cache)), alone);  // from the kept plan
  EXPECT_EQ(FormatLogCsv(RunScenario(smc, cache)), FormatLogCsv(RunScenario(smc)));
  EXPECT_EQ(cache.plans_built(), 1U);  // the controller and the start do not change the path
  EXPECT_EQ(cache.Get(a.reference), cache.Get(smc.reference));
  EXPECT_NE(cache.Get(slower.reference), cache.Get(a.reference));  // other limits
  EXPECT_NE(cache.Get(moved.reference), cache.Get(a.reference));   // another waypoint
  EXPECT_EQ(cache.plans_built(), 3U);
  EXPECT_EQ(FormatLogCsv(RunScenario(moved, cache)), FormatLogCsv(RunScenario(moved)));
  // a velocity profile is not planned: built for each run
  const Scenario profile = Load(kProfile);
  EXPECT_NE(cache.Get(profile.reference), cache.Get(profile.reference));
  EXPECT_EQ(cache.plans_built(), 3U);
}

TEST(ReferenceCacheTest, KeepsTheLastPlansUpToItsCapacity) {
  const char* path = R"(
name: path
duration_s: 1
robot: {backend: kinematic, model: ../models/pioneer3dx.yaml}
reference: {type: waypoints, waypoints_m: [[0, 0], [3, 0]]}
controller: {type: stsmc}
)";
  ReferenceCache cache(2);
  std::vector<Scenario> paths;
  for (const char* x : {"3", "4", "5"}) {
    paths.push_back(Load(path, {std::string("reference.waypoints_m[1][0]=") + x}));
  }
  for (const Scenario& s : paths) cache.Get(s.reference);
  EXPECT_EQ(cache.plans_built(), 3U);
  cache.Get(paths[2].reference);  // kept
  cache.Get(paths[1].reference);  // kept
  EXPECT_EQ(cache.plans_built(), 3U);
  cache.Get(paths[0].reference);  // the oldest, dropped: planned again
  EXPECT_EQ(cache.plans_built(), 4U);
}

TEST(RunnerTest, DivergenceEndsTheRunWithAReason) {
  // a 2 m/s reference against a robot capped at 0.1 m/s
  const Scenario sc = Load(kProfile, {"reference.knots[0][1]=2", "reference.knots[1][1]=2",
                                      "controller.limits.v_max_mps=0.1", "divergence_Lh_e_m=3"});
  const RunResult r = RunScenario(sc);
  EXPECT_EQ(r.status, RunStatus::kDiverged);
  EXPECT_NE(r.reason.find("divergence_Lh_e_m"), std::string::npos) << r.reason;
  EXPECT_LT(r.rows.size(), 601u);
  EXPECT_GT(std::abs(r.rows.back().control.error.e(0)), 3.0);
}

// the time a run's last row is after the start of its last stretch above `threshold_m`
double TimeAbove(const RunResult& r, double threshold_m) {
  double first_above = NAN;
  for (const LogRow& row : r.rows) {
    if (std::abs(row.true_error.e(0)) > threshold_m && std::isnan(first_above))
      first_above = row.t_s;
    if (std::abs(row.true_error.e(0)) <= threshold_m) first_above = NAN;
  }
  return r.rows.back().t_s - first_above;
}

// a robot capped at 0.1 m/s behind a 0.3 m/s reference falls back at 0.2 m/s: |Lh_e| passes
// 3 Lh_d = 0.9 m and stays above it, so the run ends as lost 5 s later (limits), long before
// it would diverge (50 m); with a lost_after_s longer than the run it completes as ok
TEST(RunnerTest, ARobotThatFallsBehindEndsAsLost) {
  const std::vector<std::string> slow = {"controller.limits.v_max_mps=0.1"};
  const RunResult r = RunScenario(Load(kProfile, slow));
  ASSERT_EQ(r.status, RunStatus::kLost) << r.reason;
  EXPECT_NE(r.reason.find("limits.lost_Lh_d_ratio x Lh_d = 0.9 m for 5 s"), std::string::npos)
      << r.reason;
  EXPECT_STREQ(RunStatusName(r.status), "lost");
  // the last row is the one that made it lost: 5 s after the first above 0.9 m
  EXPECT_NEAR(TimeAbove(r, 0.9), 5.0, 1e-9);
  EXPECT_LT(r.rows.size(), 601u);
  // where 3 Lh_d is above the absolute threshold, the absolute one applies: 1 m
  std::vector<std::string> wide = slow;
  wide.push_back("limits.lost_Lh_d_ratio=4");
  const RunResult w = RunScenario(Load(kProfile, wide));
  ASSERT_EQ(w.status, RunStatus::kLost) << w.reason;
  EXPECT_NE(w.reason.find("limits.lost_Lh_e_m = 1 m for 5 s"), std::string::npos) << w.reason;
  EXPECT_NEAR(TimeAbove(w, 1.0), 5.0, 1e-9);
  EXPECT_GT(w.rows.size(), r.rows.size());  // it fell back further before it was declared

  std::vector<std::string> patient = slow;
  patient.push_back("limits.lost_after_s=100");
  const RunResult p = RunScenario(Load(kProfile, patient));
  EXPECT_EQ(p.status, RunStatus::kOk) << p.reason;
  EXPECT_EQ(p.rows.size(), 601u);
  EXPECT_GT(std::abs(p.rows.back().true_error.e(0)), 5.0);
}

// a run the formation survives while its controller winds up: STSMC from behind and facing away
// on the step into a turn, behind the real firmware, commands up to 16 times RotVelMax and ends
// within 3 Lh_d of the formation, so it is not lost; it is flagged wound_up, and the paper's path
// from its bundled start is not
TEST(RunnerTest, AWoundUpRunIsFlagged) {
  LoadResult loaded =
      LoadScenario(std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/step_turn.yaml",
                   {"duration_s=25", "metrics.transient_s=10", "robot.initial_pose.x_m=-0.5",
                    "robot.initial_pose.theta_deg=180"});
  ASSERT_TRUE(loaded.scenario);
  const RunResult r = RunScenario(*loaded.scenario);
  EXPECT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].rfind("wound_up: the command was beyond limits.windup_ratio = 2 times "
                                "the firmware's caps (1 m/s, 1.745 rad/s) in ",
                                0),
            0u)
      << r.warnings[0];
  // the share the warning gives, counted here from the rows
  const double cap_v = 2.0 * 1.0, cap_w = 2.0 * 1.745;
  int beyond = 0;
  for (const LogRow& row : r.rows) {
    beyond += std::abs(row.control.command.v_mps) > cap_v ||
              std::abs(row.control.command.w_radps) > cap_w;
  }
  EXPECT_GT(beyond, 0.5 * static_cast<double>(r.rows.size()));
  EXPECT_NE(r.warnings[0].find(fmt::format("in {:.1f} % of the periods",
                                           100.0 * beyond / static_cast<double>(r.rows.size()))),
            std::string::npos)
      << r.warnings[0];
  EXPECT_GT(r.metrics.peak_w_cmd_radps, 8.0 * 1.745);
  // a share above the run's own is not flagged
  loaded.scenario->limits.windup_share = 0.99;
  EXPECT_TRUE(RunWarnings(*loaded.scenario, r.rows).empty());
  // nor is the paper's path from its bundled start
  LoadResult paper =
      LoadScenario(std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path.yaml");
  ASSERT_TRUE(paper.scenario);
  EXPECT_TRUE(RunScenario(*paper.scenario).warnings.empty());
}

// the remedy for the firmware's ramps: the controller limits its own command rate to what the
// firmware passes, and freezes the integral and sigma while it does
TEST(RunnerTest, CommandRateLimitsBoundEachPeriodsChange) {
  const RunResult r = RunScenario(Load(
      kProfile, {"controller.limits.dv_max_mps2=0.3", "controller.limits.dw_max_radps2=1.745"}));
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  Twist2 last;
  int limited = 0;
  for (const LogRow& row : r.rows) {
    const Twist2& c = row.control.command;
    EXPECT_LE(std::abs(c.v_mps - last.v_mps), 0.03 + 1e-12);
    EXPECT_LE(std::abs(c.w_radps - last.w_radps), 0.1745 + 1e-12);
    if (std::abs(row.control.command_unsaturated.v_mps - last.v_mps) > 0.03 + 1e-12) {
      ++limited;
      EXPECT_TRUE(row.control.saturated);  // the integral and sigma are frozen
    }
    last = c;
  }
  EXPECT_GT(limited, 0);  // the 0.6 m/s reaching command from rest is limited
}

}  // namespace
}  // namespace twistbench

namespace twistbench {
namespace {

// the paper's scenario on the Bullet robot with odometry feedback, behind the real firmware
// (ramps at 0.3 m/s^2 and 100 deg/s^2, w capped at 100 deg/s) and with the reference planned
// within it. The corners, where the follower needs more than the firmware's rotation rate,
// dominate: observed (true and as seen alike, since the odometry drifts 4.5 mm at most) RMS
// 2.0 cm / 0.066 rad and max 10.2 cm / 0.28 rad after 10 s; bounded with about a twofold
// margin. The odometry stays within 2 cm of the truth over the ~30 m path (observed 4.5 mm:
// the ramps keep the wheels from slipping at start-up).
TEST(BulletRunTest, StsmcTracksPaperPathOnBullet) {
  LoadResult loaded =
      LoadScenario(std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path_bullet.yaml");
  ASSERT_TRUE(loaded.scenario.has_value());
  const RunResult r = RunScenario(*loaded.scenario);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  double seen_lh = 0.0, seen_phi = 0.0;
  for (const LogRow& row : r.rows) {
    if (row.t_s < 10.0) continue;
    seen_lh = std::max(seen_lh, std::abs(row.control.error.e(0)));
    seen_phi = std::max(seen_phi, std::abs(row.control.error.e(1)));
  }
  EXPECT_LT(seen_lh, 0.2);
  EXPECT_LT(seen_phi, 0.5);
  EXPECT_LT(r.metrics.channel[0].rms, 0.04);
  EXPECT_LT(r.metrics.channel[1].rms, 0.13);
  EXPECT_LT(MaxAbsAfter(r, 0, 10.0), 0.2);
  EXPECT_LT(MaxAbsAfter(r, 1, 10.0), 0.5);
  // the feedback is the odometry
  double odometry_error = 0.0;
  for (const LogRow& row : r.rows) {
    EXPECT_EQ(row.feedback_pose.x_m, row.odometry_pose.x_m);
    odometry_error =
        std::max(odometry_error, std::hypot(row.odometry_pose.x_m - row.true_pose.x_m,
                                            row.odometry_pose.y_m - row.true_pose.y_m));
  }
  EXPECT_LT(odometry_error, 0.02);
}

TEST(BulletRunTest, TwoRunsGiveIdenticalLogs) {
  const Scenario sc = Load(kProfile, {"robot.backend=bullet", "duration_s=20"});
  EXPECT_EQ(FormatLogCsv(RunScenario(sc)), FormatLogCsv(RunScenario(sc)));
}

// at low speed inertia and slip hardly matter: the Bullet robot follows the kinematic one's
// trajectory closely (0.15 m/s, the step_turn profile slowed down). Both get ground-truth
// feedback so that the comparison is of the plants alone (with odometry, the wheels' slip in
// the hard start-up would add its ~5 cm of dead-reckoning error for good). The start itself
// differs by design: the kinematic robot takes the first 0.9 m/s command at once, the Bullet one
// spins its wheels and needs ~0.3 s (10 cm apart at 0.2 s); from 5 s on they agree within
// 1.1 cm (measured), so 3 cm.
TEST(BulletRunTest, LowSpeedTrajectoryStaysCloseToKinematic) {
  const std::vector<std::string> slow = {"reference.knots[0][1]=0.15", "reference.knots[1][1]=0.15",
                                         "reference.knots[2][1]=0.15", "reference.knots[3][1]=0.15",
                                         "reference.knots[4][1]=0.15", "duration_s=40"};
  std::vector<std::string> bullet = slow;
  bullet.push_back("robot.backend=bullet");
  bullet.push_back("controller.feedback=ground_truth");
  const RunResult kin = RunScenario(Load(kProfile, slow));
  const RunResult phys = RunScenario(Load(kProfile, bullet));
  ASSERT_EQ(kin.rows.size(), phys.rows.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < kin.rows.size(); ++k) {
    if (kin.rows[k].t_s < 5.0) continue;
    worst = std::max(worst, std::hypot(kin.rows[k].true_pose.x_m - phys.rows[k].true_pose.x_m,
                                       kin.rows[k].true_pose.y_m - phys.rows[k].true_pose.y_m));
  }
  std::printf("[ measured ] max distance kinematic-bullet = %.4f m\n", worst);
  EXPECT_LT(worst, 0.03);
}

}  // namespace
}  // namespace twistbench

// Every documented scenario key, on every backend: it changes what a run records, or it is
// refused with file:line:col; never accepted and ignored. The table covers every key of the
// table in docs/scenario.md (the test reads it), so a key documented later must be added here.
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "sim/config/schema_archive.hpp"

namespace twistbench {
namespace {

enum class Effect {
  kLog,      // the log changes
  kMetrics,  // metrics.json changes (a metrics setting)
  kRecord,   // what is recorded about the run, not the run: name, seed without draws, output,
             // snapshots
};

struct KeyCase {
  std::string key;                     // the documented key it covers
  std::vector<std::string> overrides;  // how the test sets it
  Effect effect;
  std::set<BackendType> refused_on;  // backends that must refuse it
  std::string yaml_extra;            // appended to the base file (keys --set cannot make)
  std::set<BackendType> default_on;  // where the value set is the default: no change
};

KeyCase K(std::string key, std::vector<std::string> overrides, Effect effect,
          std::set<BackendType> refused_on = {}, std::string yaml_extra = "",
          std::set<BackendType> default_on = {}) {
  return {std::move(key),        std::move(overrides),  effect,
          std::move(refused_on), std::move(yaml_extra), std::move(default_on)};
}

// a lighter robot for robot.model: the bundled file with another mass and wheel radius
std::string LightModelFile() { return ::testing::TempDir() + "twistbench_model_light.yaml"; }

// the bundled PI law of s in Python and as a plugin (scenarios/laws/), with `more`
std::vector<std::string> PythonLaw(std::vector<std::string> more = {}) {
  more.insert(more.begin(), {"controller.type=python",
                             "controller.python.module=" + std::string(TWISTBENCH_SOURCE_DIR) +
                                 "/scenarios/laws/pi_s.py",
                             "controller.python.class=PiS"});
  return more;
}
std::vector<std::string> PluginLaw(std::vector<std::string> more = {}) {
  more.insert(more.begin(), {"controller.type=plugin", "controller.plugin.library=pi_s_plugin"});
  return more;
}

std::vector<KeyCase> KeyCases() {
  using B = BackendType;
  return {
      K("name", {"name=other"}, Effect::kRecord, {}),
      K("duration_s", {"duration_s=3"}, Effect::kLog, {}),
      K("seed", {"seed=7"}, Effect::kRecord, {}),
      K("physics_rate_hz", {"physics_rate_hz=500"}, Effect::kLog, {B::kArcos}),
      K("divergence_Lh_e_m", {"divergence_Lh_e_m=0.01"}, Effect::kLog, {}),
      K("limits.lost_Lh_e_m", {"limits.lost_Lh_e_m=0.01", "limits.lost_after_s=0.5"}, Effect::kLog,
        {}),
      K("limits.lost_after_s", {"limits.lost_Lh_e_m=0.01", "limits.lost_after_s=0.2"}, Effect::kLog,
        {}),
      K("limits.lost_Lh_d_ratio", {"limits.lost_Lh_d_ratio=0.05", "limits.lost_after_s=0.5"},
        Effect::kLog, {}),
      // the dynamic robot's lag keeps this short run's command within the caps (0.70 m/s,
      // 0.48 rad/s at most): nothing to flag there, as on a run that never winds up
      K("limits.windup_ratio", {"limits.windup_ratio=1", "limits.windup_share=0"}, Effect::kMetrics,
        {}, "", {B::kDynamic}),
      K("limits.windup_share", {"limits.windup_ratio=1", "limits.windup_share=0"}, Effect::kMetrics,
        {}, "", {B::kDynamic}),
      K("robot.backend", {}, Effect::kLog, {}),
      K("robot.model", {"robot.model=" + LightModelFile()}, Effect::kLog, {}),
      K("robot.initial_pose", {"robot.initial_pose.x_m=-1.2"}, Effect::kLog, {}),
      // on dynamic the default has no ramps (its identified lag holds them): within the caps,
      // ideal changes nothing there
      K("robot.firmware", {"robot.firmware=ideal"}, Effect::kLog, {B::kArcos}, "", {B::kDynamic}),
      K("robot.firmware", {"robot.firmware.rot_accel_radps2=0.5"}, Effect::kLog, {}),
      K("robot.sensors", {"robot.sensors.gyro_rate_hz=50"}, Effect::kLog,
        {B::kKinematic, B::kDynamic, B::kArcos}),
      K("robot.sensors.gyro_rate_hz", {"robot.sensors.gyro_rate_hz=50"}, Effect::kLog,
        {B::kKinematic, B::kDynamic, B::kArcos}),
      K("robot.sensors.gyro_noise_std_radps", {"robot.sensors.gyro_noise_std_radps=0.01"},
        Effect::kLog, {B::kKinematic, B::kDynamic, B::kArcos}),
      K("robot.sensors.gyro_bias_radps", {"robot.sensors.gyro_bias_radps=0.01"}, Effect::kLog,
        {B::kKinematic, B::kDynamic, B::kArcos}),
      K("robot.arcos", {"robot.arcos.timeout_s=1"}, Effect::kLog,
        {B::kKinematic, B::kDynamic, B::kBullet, B::kMujoco}),
      K("robot.bullet.solver_iterations", {"robot.bullet.solver_iterations=2"}, Effect::kLog,
        {B::kKinematic, B::kDynamic, B::kMujoco, B::kArcos}),
      K("robot.dynamic.theta", {"robot.dynamic.theta[0]=1.2"}, Effect::kLog,
        {B::kKinematic, B::kBullet, B::kMujoco, B::kArcos}),
      // the reference's keys (per type: ReferenceKeys) are the same on every backend; one of them
      K("reference.type", {"reference.v_max_mps=0.3", "reference.alpha_max_radps2=0.2"},
        Effect::kLog, {}),
      // the base path's first 2 s are its first, straight leg: the curvature limits act there
      // only when they are tight
      K("reference.waypoints_m", {"reference.waypoints_m[1][1]=0.5"}, Effect::kLog, {}),
      K("reference.v_max_mps", {"reference.v_max_mps=0.3"}, Effect::kLog, {}),
      K("reference.a_max_mps2", {"reference.a_max_mps2=0.2"}, Effect::kLog, {}),
      K("reference.w_max_radps", {"reference.w_max_radps=0.001"}, Effect::kLog, {}),
      K("reference.a_lat_max_mps2", {"reference.a_lat_max_mps2=0.0001"}, Effect::kLog, {}),
      K("reference.alpha_max_radps2", {"reference.alpha_max_radps2=0.001"}, Effect::kLog, {}),
      K("reference.ds_m", {"reference.ds_m=0.1"}, Effect::kLog, {}),
      K("reference.leg_spacing_m", {"reference.leg_spacing_m=0.2"}, Effect::kLog, {}),
      K("formation.Lh_d_m", {"formation.Lh_d_m=0.5"}, Effect::kLog, {}),
      K("formation.phi_d_deg", {"formation.phi_d_deg=-120"}, Effect::kLog, {}),
      K("controller.type", {"controller.type=smc"}, Effect::kLog, {}),
      K("controller.period_s", {"controller.period_s=0.05"}, Effect::kLog, {}),
      K("controller.d_m", {"controller.d_m=0.3"}, Effect::kLog, {}),
      K("controller.ke", {"controller.ke[0]=2"}, Effect::kLog, {}),
      K("controller.k", {"controller.k[0]=0.5"}, Effect::kLog, {}),
      K("controller.K", {"controller.type=smc", "controller.K[0]=0.3"}, Effect::kLog, {}),
      K("controller.boundary_layer", {"controller.type=smc_bl", "controller.boundary_layer[0]=0.5"},
        Effect::kLog, {}),
      K("controller.integral_init", {"controller.integral_init=cancel_initial_error"}, Effect::kLog,
        {}),
      K("controller.feedback", {"controller.feedback=odometry"}, Effect::kLog, {B::kArcos}, "",
        {B::kBullet, B::kMujoco}),
      K("controller.feedback", {"controller.feedback=ground_truth"}, Effect::kLog, {}, "",
        {B::kKinematic, B::kDynamic, B::kArcos}),
      K("controller.feedback", {"controller.feedback=none"}, Effect::kLog, {}),
      K("controller.odometry.gyro_weight", {"controller.odometry.gyro_weight=0.3"}, Effect::kLog,
        {B::kArcos}),
      K("controller.limits", {"controller.limits.w_max_radps=0.3"}, Effect::kLog, {}),
      K("controller.limits", {"controller.limits.dw_max_radps2=0.5"}, Effect::kLog, {}),
      K("controller.limits.v_max_mps", {"controller.limits.v_max_mps=0.2"}, Effect::kLog, {}),
      K("controller.limits.w_max_radps", {"controller.limits.w_max_radps=0.3"}, Effect::kLog, {}),
      K("controller.limits.wheel_max_radps", {"controller.limits.wheel_max_radps=3"}, Effect::kLog,
        {}),
      K("controller.limits.dv_max_mps2", {"controller.limits.dv_max_mps2=0.1"}, Effect::kLog, {}),
      K("controller.limits.dw_max_radps2", {"controller.limits.dw_max_radps2=0.5"}, Effect::kLog,
        {}),
      // the laws from outside: each key of theirs makes the run another law's
      K("controller.python", PythonLaw(), Effect::kLog, {}),
      K("controller.python.module", PythonLaw(), Effect::kLog, {}),
      K("controller.python.class", PythonLaw(), Effect::kLog, {}),
      K("controller.python.params", PythonLaw({"controller.python.params.kp=0.3"}), Effect::kLog,
        {}),
      K("controller.python.interpreter", PythonLaw({"controller.python.interpreter=python3"}),
        Effect::kLog, {}),
      K("controller.python.timeout_s", PythonLaw({"controller.python.timeout_s=30"}), Effect::kLog,
        {}),
      K("controller.plugin", PluginLaw(), Effect::kLog, {}),
      K("controller.plugin.library", PluginLaw(), Effect::kLog, {}),
      K("controller.plugin.params", PluginLaw({"controller.plugin.params.kp=0.3"}), Effect::kLog,
        {}),
      K("metrics.transient_s", {"metrics.transient_s=1"}, Effect::kMetrics, {}),
      K("metrics.settling_band", {"metrics.settling_band[0]=5"}, Effect::kMetrics, {}),
      K("metrics.reaching_band", {"metrics.reaching_band[0]=5"}, Effect::kMetrics, {}),
      K("metrics.dwell_s", {"metrics.reaching_band[0]=5", "metrics.dwell_s=0.5"}, Effect::kMetrics,
        {}),
      K("output.dir", {"output.dir=/tmp/elsewhere"}, Effect::kRecord, {}),
      K("snapshots.times_s", {"snapshots.times_s[0]=1.5"}, Effect::kRecord, {},
        "snapshots: {times_s: [1]}\n"),
      K("snapshots.every_s", {"snapshots.every_s=1"}, Effect::kRecord, {}),
      K("snapshots.camera", {"snapshots.every_s=1", "snapshots.camera=chase"}, Effect::kRecord, {}),
      K("snapshots.size_px", {"snapshots.every_s=1", "snapshots.size_px[0]=320"}, Effect::kRecord,
        {}),
  };
}

// `disturbances` and `parameter_errors` have their own per-backend tests (disturbance tests:
// physics-only entries refused on the kinematic robot; ArcosScenarioTest: both refused on arcos).
// The keys of the other reference types than the base file's waypoints are the reference's
// shape, which no backend sees: their loading and their trajectories are tested in
// tests/sim/scenario_loader_test.cpp and tests/controller/ (velocity profile, CSV table), as
// are a path family's (the waypoints it draws: PathFamilyTest, ScenarioLoaderTest) and a
// multisine's (ExcitationTest, ScenarioLoaderTest; an identification runs it: IdentifyTest).
const std::set<std::string> kCoveredElsewhere = {"disturbances",
                                                 "parameter_errors",
                                                 "reference.initial_pose",
                                                 "reference.knots",
                                                 "reference.file",
                                                 "reference.path_family",
                                                 "reference.path_family.family",
                                                 "reference.path_family.path_seed",
                                                 "reference.path_family.legs",
                                                 "reference.path_family.leg_m",
                                                 "reference.path_family.turn_deg",
                                                 "reference.path_family.change_deg",
                                                 "reference.path_family.lane_m",
                                                 "reference.path_family.radius_m",
                                                 "reference.v_mean_mps",
                                                 "reference.v_amplitude_mps",
                                                 "reference.w_mean_radps",
                                                 "reference.w_amplitude_radps",
                                                 "reference.frequencies_hz",
                                                 "reference.start_s"};

std::string KeysBase(BackendType backend) {
  const std::string robot = BackendName(backend);
  std::string yaml = "name: keys\nduration_s: 2\nrobot:\n  backend: " + robot +
                     "\n  model: ../models/pioneer3dx.yaml\n"
                     "  initial_pose: {x_m: -0.8, y_m: -0.5, theta_deg: 20}\n";
  if (backend == BackendType::kArcos) yaml += "  arcos: {port: 8101}\n";
  yaml +=
      "reference: {type: waypoints, waypoints_m: [[0, 0], [3, 0], [4, 2.5]]}\n"
      "controller: {type: stsmc}\n";
  return yaml;
}

TEST(BackendKeysTest, EveryDocumentedKeyIsCovered) {
  std::ifstream doc(std::string(TWISTBENCH_SOURCE_DIR) + "/docs/scenario.md");
  ASSERT_TRUE(doc.good());
  std::set<std::string> covered = kCoveredElsewhere;
  for (const KeyCase& c : KeyCases()) covered.insert(c.key);
  const std::regex row(R"(^\| `([a-z_A-Z.]+)` \|)");
  std::string line;
  int documented = 0;
  bool in_keys = false;
  while (std::getline(doc, line)) {
    if (line.rfind("## ", 0) == 0 || line.rfind("### ", 0) == 0) in_keys = line == "## Keys";
    std::smatch m;
    if (!in_keys) continue;
    if (!std::regex_search(line, m, row)) continue;
    ++documented;
    EXPECT_TRUE(covered.count(m[1].str())) << m[1].str() << " is documented but not walked";
  }
  EXPECT_GT(documented, 30);
}

// the `backends` each key's declaration names (sim/scenario/scenario.hpp), by key path
class DeclaredBackends : public yaml_read::SchemaWalk<DeclaredBackends> {
 public:
  template <typename T>
  void Key(const schema::Meta& m, const T&) {
    if (!m.backends.every()) found[PathOf(m.key)] = m.backends;
  }
  std::map<std::string, schema::Backends> found;
};

// What a key's declaration says about the backends that take it is what the loader does: each
// case walking the key (or a key of the map) is refused on exactly the other backends.
TEST(BackendKeysTest, TheDeclaredBackendsAreTheOnesThatTakeTheKey) {
  Scenario probe;
  DeclaredBackends declared;
  probe.Serialize(declared);
  ASSERT_GE(declared.found.size(), 5u);
  for (const auto& [key, backends] : declared.found) {
    std::set<BackendType> refused;
    for (const BackendTraits& b : kBackendTraits) {
      if (!BackendTakes(backends, b.type)) refused.insert(b.type);
    }
    int walked = 0;
    for (const KeyCase& c : KeyCases()) {
      if (c.key != key && c.key.rfind(key + ".", 0) != 0) continue;
      ++walked;
      EXPECT_EQ(c.refused_on, refused) << c.key << " is declared for " << BackendsTaking(backends);
    }
    EXPECT_TRUE(walked > 0 || kCoveredElsewhere.count(key)) << key << " is walked by no case";
  }
}

TEST(BackendKeysTest, EveryKeyChangesTheRunOrIsRefusedOnEveryBackend) {
  {
    std::ifstream in(std::string(TWISTBENCH_SOURCE_DIR) + "/models/pioneer3dx.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string model = text.str();
    model = std::regex_replace(model, std::regex("\nmass_kg: 9 "), "\nmass_kg: 6 ");
    model =
        std::regex_replace(model, std::regex("\nwheel_radius_m: 0.0975"), "\nwheel_radius_m: 0.09");
    std::ofstream(LightModelFile()) << model;
  }
  const std::string file = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/test_keys.yaml";
  for (const BackendTraits& traits : kBackendTraits) {
    const BackendType backend = traits.type;
    const std::string base_yaml = KeysBase(backend);
    const LoadResult base = LoadScenarioFromString(base_yaml, file, {});
    for (const ConfigError& e : base.errors) ADD_FAILURE() << e.Format();
    ASSERT_TRUE(base.errors.empty());
    std::string base_log, base_metrics;
    if (IsSimulated(backend)) {
      const RunResult r = RunScenario(*base.scenario);
      base_log = FormatLogCsv(r);
      base_metrics = FormatMetricsJson(*base.scenario, r);
    }
    for (const KeyCase& c : KeyCases()) {
      if (c.overrides.empty()) continue;  // robot.backend: this loop
      const std::string what = c.key + " on backend " + BackendName(backend);
      const LoadResult loaded = LoadScenarioFromString(base_yaml + c.yaml_extra, file, c.overrides);
      if (c.refused_on.count(backend)) {
        ASSERT_FALSE(loaded.errors.empty()) << what << " was accepted";
        const ConfigError& e = loaded.errors.front();
        EXPECT_EQ(e.file, "--set") << what;
        EXPECT_GE(e.line, 1) << what;
        EXPECT_GE(e.column, 1) << what;
        EXPECT_EQ(e.key_path.rfind(c.key.substr(0, c.key.find('.')), 0), 0u) << e.Format();
        continue;
      }
      ASSERT_TRUE(loaded.errors.empty()) << what << ": " << loaded.errors.front().Format();
      if (!IsSimulated(backend) || c.effect == Effect::kRecord) continue;
      const RunResult r = RunScenario(*loaded.scenario);
      if (c.default_on.count(backend)) {
        EXPECT_EQ(FormatLogCsv(r), base_log) << what << " is the default here";
      } else if (c.effect == Effect::kLog) {
        EXPECT_NE(FormatLogCsv(r), base_log) << what << " changed nothing in the log";
      } else {
        EXPECT_EQ(FormatLogCsv(r), base_log) << what;
        EXPECT_NE(FormatMetricsJson(*loaded.scenario, r), base_metrics)
            << what << " changed no metric";
      }
    }
  }
  std::filesystem::remove(LightModelFile());
}

}  // namespace
}  // namespace twistbench

// ---------------------------------------------------------------------------------------------
// The backends' tables are generated from the folders: every sim/<name>/ with a backend.cpp is
// a row of kBackendTraits and has its factory, and a factory makes what its words say.
// ---------------------------------------------------------------------------------------------
#include <filesystem>

#include "sim/hal/backend_factory.hpp"

namespace twistbench {
namespace {

TEST(BackendFactoryTest, EveryBackendFolderIsARowWithItsFactory) {
  std::set<std::string> folders;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(TWISTBENCH_SOURCE_DIR) + "/sim")) {
    if (std::filesystem::exists(entry.path() / "backend.cpp")) {
      folders.insert(entry.path().filename().string());
    }
  }
  std::set<std::string> rows;
  for (const BackendTraits& traits : kBackendTraits) rows.insert(traits.name);
  EXPECT_EQ(rows, folders);
  EXPECT_GE(rows.size(), 4u);

  LoadResult loaded =
      LoadScenario(std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path_ideal.yaml");
  ASSERT_TRUE(loaded.errors.empty());
  for (const BackendTraits& traits : kBackendTraits) {
    const BackendFactory& factory = FactoryOf(traits.type);
    ASSERT_NE(factory.make, nullptr) << traits.name;
    EXPECT_EQ(factory.make_engine != nullptr, IsPhysicsEngine(traits.type)) << traits.name;
    EXPECT_FALSE(traits.doc.empty()) << traits.name;
    Scenario scenario = *loaded.scenario;
    scenario.robot.backend = traits.type;
    MadeRobot made = MakeRobot(scenario, scenario.robot.model);
    ASSERT_NE(made.robot, nullptr) << traits.name;
    // a simulated backend's robot is the plant the runner steps; another has none, and keeps
    // its own time, which the runner paces the periods to (robot.arcos.speed)
    EXPECT_EQ(made.plant != nullptr, IsSimulated(traits.type)) << traits.name;
    EXPECT_EQ(made.robot->WallClockSpeed(), made.plant != nullptr ? 0.0 : 1.0) << traits.name;
    if (made.plant == nullptr) {
      scenario.robot.arcos.speed = 2.5;
      EXPECT_EQ(MakeRobot(scenario, scenario.robot.model).robot->WallClockSpeed(), 2.5);
    }
    if (made.plant != nullptr) {
      EXPECT_EQ(dynamic_cast<SimulatedPlant*>(made.robot.get()), made.plant) << traits.name;
      const Pose2 start = made.plant->GroundTruthPose();
      EXPECT_NEAR(start.x_m, scenario.robot.initial_pose.x_m, 1e-9) << traits.name;
      EXPECT_NEAR(start.y_m, scenario.robot.initial_pose.y_m, 1e-9) << traits.name;
    }
  }
}

}  // namespace
}  // namespace twistbench
