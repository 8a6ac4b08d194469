#include "sim/loader/scenario_loader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/loader/yaml_tree.hpp"

namespace twistbench {
namespace {

using testing::At;
using testing::kData;
using testing::kSourceDir;
using testing::Messages;
const std::string& kFile = testing::kInlineFile;

LoadResult Load(std::string_view yaml, const std::vector<std::string>& overrides = {}) {
  return LoadScenarioFromString(yaml, kFile, overrides);
}

// lines 1-5
constexpr std::string_view kHead =
    "name: t\n"
    "duration_s: 10\n"
    "robot:\n"
    "  backend: kinematic\n"
    "  model: ../../models/pioneer3dx.yaml\n";
// lines 6-8
constexpr std::string_view kWaypoints =
    "reference:\n"
    "  type: waypoints\n"
    "  waypoints_m: [[0, 0], [1, 0]]\n";

// a valid scenario whose controller map goes on at line 11 with `extra`
std::string WithController(std::string_view extra) {
  return std::string(kHead) + std::string(kWaypoints) + "controller:\n  type: stsmc\n" +
         std::string(extra);
}

// a scenario with `reference` (from line 6) and a valid controller after it
std::string WithReference(std::string_view reference) {
  return std::string(kHead) + std::string(reference) + "controller:\n  type: stsmc\n";
}

TEST(ScenarioLoaderTest, LoadsFullScenarioFile) {
  const LoadResult result = LoadScenario(kData + "/scenario_full.yaml");
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  ASSERT_TRUE(result.scenario.has_value());
  const Scenario& s = *result.scenario;
  // degrees become radians exactly as DegToRad computes them; 1e-15 is a few ulps of pi/2
  constexpr double kTol = 1e-15;

  EXPECT_EQ(s.file, std::filesystem::path(kData + "/scenario_full.yaml"));
  EXPECT_EQ(s.name, "full_scenario-1.0");
  EXPECT_EQ(s.duration_s, 80.0);
  EXPECT_EQ(s.seed, 18446744073709551615ULL);
  EXPECT_EQ(s.physics_rate_hz, 500.0);
  EXPECT_EQ(s.divergence_Lh_e_m, 20.0);

  EXPECT_EQ(s.robot.backend, BackendType::kKinematic);
  EXPECT_EQ(s.robot.model_file, std::filesystem::path(kSourceDir + "/models/pioneer3dx.yaml"));
  EXPECT_EQ(s.robot.model.name, "pioneer3dx");
  EXPECT_EQ(s.robot.model.mass_kg, 9.0);
  EXPECT_EQ(s.robot.model.geometry.wheel_radius_m, 0.0975);
  EXPECT_EQ(s.robot.model.geometry.track_m, 0.33);
  EXPECT_EQ(s.robot.model.max_wheel_speed_radps, 12.3);
  EXPECT_EQ(s.robot.model.encoder_ticks_per_wheel_rev, 76600.0);
  EXPECT_EQ(s.robot.initial_pose.x_m, 0.5);
  EXPECT_EQ(s.robot.initial_pose.y_m, -0.25);
  EXPECT_NEAR(s.robot.initial_pose.theta_rad, std::numbers::pi / 2, kTol);

  EXPECT_EQ(s.reference.type, ReferenceType::kWaypoints);
  ASSERT_EQ(s.reference.waypoints_m.size(), 3u);
  EXPECT_EQ(s.reference.waypoints_m[1], Eigen::Vector2d(2, 0));
  EXPECT_EQ(s.reference.waypoints_m[2], Eigen::Vector2d(2, 2));
  EXPECT_EQ(s.reference.limits.v_max_mps, 0.4);
  EXPECT_EQ(s.reference.limits.a_max_mps2, 0.2);
  EXPECT_EQ(s.reference.limits.w_max_radps, 0.8);
  EXPECT_EQ(s.reference.limits.a_lat_max_mps2, 0.5);
  EXPECT_EQ(s.reference.limits.ds_m, 0.01);

  EXPECT_EQ(s.formation.Lh_d_m, 0.5);
  EXPECT_NEAR(s.formation.phi_d_rad, -std::numbers::pi / 2, kTol);

  const ControllerConfig& c = s.controller;
  EXPECT_EQ(c.type, "smc_bl");
  EXPECT_EQ(c.period_s, 0.05);
  EXPECT_EQ(c.d_m, 0.15);
  EXPECT_EQ(c.ke, (std::array<double, 2>{1.0, 0.5}));
  EXPECT_EQ(c.k, (std::array<double, 4>{0.1, 0.2, 0.01, 0.02}));
  EXPECT_EQ(c.smc_gain, (std::array<double, 2>{0.3, 0.4}));
  EXPECT_EQ(c.boundary_layer, (std::array<double, 2>{0.1, 0.2}));
  EXPECT_EQ(c.integral_init, IntegralInit::kCancelInitialError);
  EXPECT_EQ(c.limits.v_max_mps, 1.2);
  EXPECT_EQ(c.limits.w_max_radps, 3.0);
  EXPECT_EQ(c.limits.wheel_max_radps, 12.0);

  EXPECT_EQ(s.metrics.transient_s, 5.0);
  EXPECT_EQ(s.metrics.settling_band, (std::array<double, 2>{0.01, 0.02}));
  EXPECT_EQ(s.metrics.reaching_band, (std::array<double, 2>{0.03, 0.04}));
  EXPECT_EQ(s.metrics.dwell_s, 1.5);
  EXPECT_EQ(s.output.dir, std::filesystem::path(kData + "/runs/full"));
  EXPECT_NE(result.effective_yaml.find("name: full_scenario-1.0"), std::string::npos);
}

TEST(ScenarioLoaderTest, AppliesStructDefaults) {
  const LoadResult result = Load(WithController(""));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  const Scenario& s = *result.scenario;
  const Scenario defaults;
  const ControllerConfig controller;
  const PlannerLimits limits;
  EXPECT_EQ(s.seed, defaults.seed);
  EXPECT_EQ(s.physics_rate_hz, 200.0);  // the kinematic robot's: the firmware's 5 ms cycle
  EXPECT_EQ(s.divergence_Lh_e_m, defaults.divergence_Lh_e_m);
  EXPECT_EQ(s.robot.initial_pose.x_m, 0.0);
  EXPECT_EQ(s.robot.initial_pose.theta_rad, 0.0);
  EXPECT_EQ(s.formation.Lh_d_m, FormationConfig{}.Lh_d_m);
  EXPECT_EQ(s.formation.phi_d_rad, FormationConfig{}.phi_d_rad);
  EXPECT_EQ(s.controller.type, "stsmc");
  EXPECT_EQ(s.controller.period_s, controller.period_s);
  EXPECT_EQ(s.controller.d_m, controller.d_m);
  EXPECT_EQ(s.controller.ke, controller.ke);
  EXPECT_EQ(s.controller.k, controller.k);
  EXPECT_EQ(s.controller.smc_gain, controller.smc_gain);
  EXPECT_EQ(s.controller.boundary_layer, controller.boundary_layer);
  EXPECT_EQ(s.controller.integral_init, IntegralInit::kZero);
  EXPECT_TRUE(std::isinf(s.controller.limits.v_max_mps));
  EXPECT_TRUE(std::isinf(s.controller.limits.w_max_radps));
  EXPECT_TRUE(std::isinf(s.controller.limits.wheel_max_radps));
  EXPECT_EQ(s.reference.limits.v_max_mps, limits.v_max_mps);
  EXPECT_EQ(s.reference.limits.ds_m, limits.ds_m);
  EXPECT_TRUE(std::isinf(s.reference.limits.a_lat_max_mps2));
  EXPECT_EQ(s.metrics.transient_s, MetricsConfig{}.transient_s);
  EXPECT_EQ(s.metrics.settling_band, MetricsConfig{}.settling_band);
  EXPECT_TRUE(s.output.dir.empty());
}

TEST(ScenarioLoaderTest, LoadsVelocityProfileInDegrees) {
  const LoadResult result =
      Load(WithReference("reference:\n"
                         "  type: velocity_profile\n"
                         "  initial_pose: {theta_deg: 180}\n"
                         "  knots: [[0, 0.1, 0], [5, 0.1, 0], [5, 0.2, 0.1], [10, 0.2, 0.1]]\n"));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  const ReferenceSpec& ref = result.scenario->reference;
  EXPECT_EQ(ref.type, ReferenceType::kVelocityProfile);
  EXPECT_EQ(ref.initial_pose.x_m, 0.0);
  EXPECT_NEAR(ref.initial_pose.theta_rad, std::numbers::pi, 1e-15);  // a few ulps of pi
  ASSERT_EQ(ref.knots.size(), 4u);
  EXPECT_EQ(ref.knots[2].t_s, 5.0);
  EXPECT_EQ(ref.knots[2].v_mps, 0.2);
  EXPECT_EQ(ref.knots[2].w_radps, 0.1);
}

TEST(ScenarioLoaderTest, LoadsCsvReferenceRelativeToScenario) {
  const LoadResult result = LoadScenario(kData + "/scenario_csv.yaml");
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  const ReferenceSpec& ref = result.scenario->reference;
  EXPECT_EQ(ref.type, ReferenceType::kCsv);
  EXPECT_EQ(ref.file, std::filesystem::path(kData + "/reference_ok.csv"));
  ASSERT_EQ(ref.table.size(), 3u);
  EXPECT_EQ(ref.table[2].t_s, 2.5);
  EXPECT_EQ(ref.table[2].pose.x_m, 0.25);
  EXPECT_EQ(ref.table[2].pose.y_m, 1e-3);
  EXPECT_EQ(ref.table[2].pose.theta_rad, -0.5);
  EXPECT_EQ(ref.table[2].v_mps, 0.1);
  EXPECT_EQ(ref.table[2].w_radps, -0.05);
}

TEST(ScenarioLoaderTest, MakeReferenceBuildsEachType) {
  // the builders are tested in tests/controller; here only that each type reaches its builder.
  // 1e-12 is far above the rounding of an interpolation at a knot and far below any mix-up.
  constexpr double kTol = 1e-12;
  const LoadResult csv = LoadScenario(kData + "/scenario_csv.yaml");
  ASSERT_TRUE(csv.scenario.has_value());
  const auto table = MakeReference(csv.scenario->reference);
  ASSERT_NE(table, nullptr);
  EXPECT_NEAR(table->Sample(1.0).pose.x_m, 0.1, kTol);
  EXPECT_NEAR(table->Sample(1.0).w_radps, 0.05, kTol);

  const LoadResult profile =
      Load(WithReference("reference:\n"
                         "  type: velocity_profile\n"
                         "  initial_pose: {x_m: 3}\n"
                         "  knots: [[0, 0.25, 0]]\n"));
  ASSERT_TRUE(profile.scenario.has_value());
  const auto velocity = MakeReference(profile.scenario->reference);
  ASSERT_NE(velocity, nullptr);
  EXPECT_NEAR(velocity->Sample(0.0).pose.x_m, 3.0, kTol);
  EXPECT_NEAR(velocity->Sample(0.0).v_mps, 0.25, kTol);

  const LoadResult planned = Load(WithController(""));
  ASSERT_TRUE(planned.scenario.has_value());
  const auto path = MakeReference(planned.scenario->reference);
  ASSERT_NE(path, nullptr);
  EXPECT_NEAR(path->Sample(0.0).pose.x_m, 0.0, kTol);
  EXPECT_NEAR(path->Sample(0.0).v_mps, 0.0, kTol);  // starts at rest
}

TEST(ScenarioLoaderTest, UnknownKeySuggestsNearestKey) {
  EXPECT_EQ(
      Messages(Load(WithController("  dm: 0.2\n"))),
      std::vector<std::string>{At(11, 3, "controller.dm: unknown key (did you mean \"d_m\"?)")});
}

TEST(ScenarioLoaderTest, UnknownKeyWithoutNearKey) {
  EXPECT_EQ(Messages(Load(WithController("  gains: [1, 2]\n"))),
            std::vector<std::string>{At(11, 3, "controller.gains: unknown key")});
}

TEST(ScenarioLoaderTest, StringWhereNumberWanted) {
  EXPECT_EQ(
      Messages(Load(WithController("  period_s: fast\n"))),
      std::vector<std::string>{At(11, 13, "controller.period_s: expected a number (got fast)")});
  EXPECT_EQ(
      Messages(Load(WithController("  period_s: \"0.1\"\n"))),
      std::vector<std::string>{At(11, 13, "controller.period_s: expected a number (got \"0.1\")")});
}

TEST(ScenarioLoaderTest, MapWhereListWanted) {
  EXPECT_EQ(Messages(Load(WithController("  ke: {a: 1}\n"))),
            std::vector<std::string>{
                At(11, 7, "controller.ke: expected a list of 2 numbers (got a map)")});
}

TEST(ScenarioLoaderTest, WrongListLength) {
  EXPECT_EQ(Messages(Load(WithController("  k: [1, 2, 3]\n"))),
            std::vector<std::string>{
                At(11, 6, "controller.k: expected a list of 4 numbers (got 3 items)")});
}

TEST(ScenarioLoaderTest, MissingRequiredKeyPointsAtParentMap) {
  const std::string yaml = std::string(kHead) + std::string(kWaypoints) +
                           "controller:\n"
                           "  period_s: 0.1\n";
  EXPECT_EQ(Messages(Load(yaml)),
            std::vector<std::string>{At(10, 3, "controller.type: missing required key")});
  EXPECT_EQ(Messages(Load(std::string(kHead) + std::string(kWaypoints))),
            std::vector<std::string>{At(1, 1, "controller: missing required key")});
}

TEST(ScenarioLoaderTest, PeriodMustBePositive) {
  EXPECT_EQ(Messages(Load(WithController("  period_s: 0\n"))),
            std::vector<std::string>{At(11, 13, "controller.period_s: must be > 0 (got 0)")});
  EXPECT_EQ(Messages(Load(WithController("  period_s: -0.1\n"))),
            std::vector<std::string>{At(11, 13, "controller.period_s: must be > 0 (got -0.1)")});
}

TEST(ScenarioLoaderTest, DMustBePositive) {
  EXPECT_EQ(Messages(Load(WithController("  d_m: 0\n"))),
            std::vector<std::string>{At(11, 8, "controller.d_m: must be > 0 (got 0)")});
}

TEST(ScenarioLoaderTest, NanIsRejected) {
  EXPECT_EQ(Messages(Load(WithController("  d_m: .nan\n"))),
            std::vector<std::string>{At(11, 8, "controller.d_m: must be finite (got .nan)")});
}

TEST(ScenarioLoaderTest, InfinityIsRejected) {
  EXPECT_EQ(Messages(Load(WithController("  ke: [.inf, 1]\n  limits: {v_max_mps: -.inf}\n"))),
            (std::vector<std::string>{
                At(11, 8, "controller.ke[0]: must be finite (got .inf)"),
                At(12, 23, "controller.limits.v_max_mps: must be finite (got -.inf)")}));
}

TEST(ScenarioLoaderTest, BadEnumListsTheChoices) {
  const std::string yaml = std::string(kHead) + std::string(kWaypoints) +
                           "controller:\n"
                           "  type: pid\n";
  EXPECT_EQ(Messages(Load(yaml)),
            std::vector<std::string>{At(
                10, 9, "controller.type: must be one of " + testing::LawChoices() + " (got pid)")});
}

TEST(ScenarioLoaderTest, CancelInitialErrorNeedsPositiveKe) {
  EXPECT_EQ(Messages(Load(WithController("  ke: [1.25, 0]\n"
                                         "  integral_init: cancel_initial_error\n"))),
            std::vector<std::string>{
                At(12, 18,
                   "controller.integral_init: cancel_initial_error needs ke > 0 on both "
                   "channels (got ke = [1.25, 0])")});
}

TEST(ScenarioLoaderTest, PeriodMustBeWholeNumberOfPhysicsSteps) {
  EXPECT_EQ(Messages(Load(WithController("  period_s: 0.10025\n"))),
            std::vector<std::string>{
                At(11, 13,
                   "controller.period_s: must be a whole multiple of the physics step "
                   "1/physics_rate_hz = 0.0005 s (got 0.10025)")});
  // the default step count, 200, is accepted
  EXPECT_TRUE(Load(WithController("  period_s: 0.1\n")).errors.empty());
}

// a file that names no physics rate gets its backend's: the firmware's cycle on the kinematic
// and dynamic robots, whose steps are exact between the cycle's changes of the wheel speeds;
// the convergence study's rates on the engines; 2 kHz where the period is not a whole number of
// the backend's steps
TEST(ScenarioLoaderTest, PhysicsRateDefaultsByBackend) {
  const auto rate = [](const std::vector<std::string>& overrides) {
    const LoadResult r = Load(WithController("  period_s: 0.1\n"), overrides);
    EXPECT_TRUE(r.errors.empty()) << r.errors.front().Format();
    return r.scenario ? r.scenario->physics_rate_hz : 0.0;
  };
  EXPECT_EQ(rate({}), 200.0);
  EXPECT_EQ(rate({"robot.backend=dynamic"}), 200.0);
  EXPECT_EQ(rate({"robot.backend=bullet"}), 1600.0);
  EXPECT_EQ(rate({"robot.backend=mujoco"}), 2000.0);
  EXPECT_EQ(rate({"controller.period_s=0.0025"}), kDefaultPhysicsRateHz);
  EXPECT_EQ(rate({"robot.backend=bullet", "controller.period_s=0.001"}), kDefaultPhysicsRateHz);
  EXPECT_EQ(rate({"controller.period_s=0.005"}), 200.0);
  EXPECT_EQ(rate({"physics_rate_hz=1000"}), 1000.0);
  // the run's record states the rate the run used
  const LoadResult r = Load(WithController(""));
  ASSERT_TRUE(r.scenario);
  EXPECT_NE(r.effective_yaml.find("\nphysics_rate_hz: 200\n"), std::string::npos)
      << r.effective_yaml;
}

TEST(ScenarioLoaderTest, DuplicateKey) {
  EXPECT_EQ(
      Messages(Load(WithController("  d_m: 0.2\n  d_m: 0.3\n"))),
      std::vector<std::string>{At(12, 3, "controller.d_m: duplicate key (first at line 11)")});
}

TEST(ScenarioLoaderTest, SeedMustBeUnsigned) {
  EXPECT_EQ(Messages(Load("seed: -1\n" + WithController(""))),
            std::vector<std::string>{At(1, 7, "seed: expected a whole number >= 0 (got -1)")});
}

TEST(ScenarioLoaderTest, KnotTimesGoingBackwards) {
  EXPECT_EQ(Messages(Load(WithReference("reference:\n"
                                        "  type: velocity_profile\n"
                                        "  knots:\n"
                                        "    - [0, 0.1, 0]\n"
                                        "    - [2, 0.1, 0]\n"
                                        "    - [1, 0.2, 0]\n"))),
            std::vector<std::string>{
                At(11, 8, "reference.knots[2][0]: times must be non-decreasing (got 1 after 2)")});
}

TEST(ScenarioLoaderTest, ThreeKnotsAtOneTime) {
  EXPECT_EQ(
      Messages(Load(WithReference("reference:\n"
                                  "  type: velocity_profile\n"
                                  "  knots:\n"
                                  "    - [0, 0.1, 0]\n"
                                  "    - [1, 0.1, 0]\n"
                                  "    - [1, 0.2, 0]\n"
                                  "    - [1, 0.3, 0]\n"))),
      std::vector<std::string>{At(
          12, 8, "reference.knots[3][0]: at most two knots may share a time (got a third at 1)")});
}

TEST(ScenarioLoaderTest, FirstKnotMustBeAtZero) {
  EXPECT_EQ(Messages(Load(WithReference("reference:\n"
                                        "  type: velocity_profile\n"
                                        "  knots: [[0.5, 0.1, 0]]\n"))),
            std::vector<std::string>{
                At(8, 12, "reference.knots[0][0]: the first knot must be at t = 0 (got 0.5)")});
}

TEST(ScenarioLoaderTest, ReferenceKeyOfAnotherType) {
  EXPECT_EQ(
      Messages(Load(WithReference(std::string(kWaypoints) + "  file: path.csv\n"))),
      std::vector<std::string>{At(9, 3, "reference.file: not used by reference type waypoints")});
}

// a multisine: its frequencies are checked one by one, and against the control rate
TEST(ScenarioLoaderTest, MultisineFrequenciesBelowHalfTheControlRate) {
  const LoadResult ok =
      Load(WithReference("reference:\n"
                         "  type: multisine\n"
                         "  v_mean_mps: 0.2\n"
                         "  v_amplitude_mps: 0.05\n"
                         "  frequencies_hz: [0.1, 0.5]\n"));
  ASSERT_TRUE(ok.scenario) << ::testing::PrintToString(Messages(ok));
  EXPECT_EQ(ok.scenario->reference.multisine.frequencies_hz, (std::vector<double>{0.1, 0.5}));
  EXPECT_EQ(ok.scenario->reference.end_s, 10.0);
  EXPECT_EQ(Messages(Load(WithReference("reference:\n"
                                        "  type: multisine\n"
                                        "  frequencies_hz: [0.1, 5, 0.1, -1]\n"))),
            (std::vector<std::string>{
                At(8, 25,
                   "reference.frequencies_hz[1]: must be below 1 / (2 controller.period_s) = 5 "
                   "Hz (got 5)"),
                At(8, 28, "reference.frequencies_hz[2]: a frequency twice (got 0.1)"),
                At(8, 33, "reference.frequencies_hz[3]: must be > 0 (got -1)")}));
  EXPECT_EQ(Messages(Load(WithReference("reference:\n"
                                        "  type: multisine\n"
                                        "  v_amplitude_mps: 0.1\n"))),
            std::vector<std::string>{At(7, 3, "reference.frequencies_hz: missing required key")});
  EXPECT_EQ(Messages(Load(WithReference("reference:\n"
                                        "  type: multisine\n"
                                        "  frequencies_hz: [0.1]\n"),
                          {"duration_s=30000"})),
            std::vector<std::string>{"--set:1:12: duration_s: a multisine reference is sampled "
                                     "every 10 ms: at most 20000 s (got 30000)"});
}

// robot.dynamic.theta: the model file's unless given; positive masses and time constants
TEST(ScenarioLoaderTest, DynamicThetaIsTheModelFilesUnlessGiven) {
  const std::string head =
      "name: t\nduration_s: 10\nrobot:\n  backend: dynamic\n  model: "
      "../../models/pioneer3dx.yaml\n";
  const LoadResult ok = Load(head + std::string(kWaypoints) + "controller:\n  type: stsmc\n");
  ASSERT_TRUE(ok.scenario) << ::testing::PrintToString(Messages(ok));
  EXPECT_EQ(ok.scenario->robot.dynamic.theta, ok.scenario->robot.model.dynamic_theta);
  // the default firmware in front of it: the caps, no ramps
  EXPECT_TRUE(std::isinf(ok.scenario->robot.firmware.limits.trans_accel_mps2));
  EXPECT_EQ(ok.scenario->robot.firmware.limits.trans_vel_max_mps, 1.0);
  const LoadResult given = Load(head + "  dynamic: {theta: [1, 0.5, 0, -2, 0, 1]}\n" +
                                std::string(kWaypoints) + "controller:\n  type: stsmc\n");
  EXPECT_EQ(Messages(given), std::vector<std::string>{
                                 At(6, 32, "robot.dynamic.theta[3]: th4 must be > 0 (got -2)")});
}

TEST(ScenarioLoaderTest, WaypointsNeedTwoDistinctPoints) {
  EXPECT_EQ(
      Messages(Load(WithReference("reference:\n"
                                  "  type: waypoints\n"
                                  "  waypoints_m: [[1, 2], [1, 2]]\n"))),
      std::vector<std::string>{
          At(8, 25,
             "reference.waypoints_m[1]: consecutive points must be distinct (got [1, 2] twice)")});
}

// the planner's own demands, refused by the loader: points closer than 1 mm (here so close
// that their distance underflows), more knots than a plan may have
TEST(ScenarioLoaderTest, WaypointsAtLeastAMillimetreApartAndAPlanOfBoundedSize) {
  struct Case {
    const char* lines;  // the reference's keys after its type
    int line, column;
    const char* message;
  };
  const Case cases[] = {
      {"  waypoints_m: [[0, 0], [1e-200, 0], [3, 0]]\n", 8, 25,
       "reference.waypoints_m[1]: consecutive points must be at least 0.001 m apart (got "
       "[1e-200, 0], 1e-200 m from the one before)"},
      {"  waypoints_m: [[0, 0], [3, 0]]\n  leg_spacing_m: 1e-9\n", 9, 18,
       "reference.leg_spacing_m: must be >= 0.001 m, the closest waypoints may be (got 1e-09)"},
      {"  waypoints_m: [[0, 0], [1000, 0]]\n  leg_spacing_m: 0.001\n", 9, 18,
       "reference.leg_spacing_m: the path is 1000 m long: 1e+06 points every leg_spacing_m = "
       "0.001 m, more than the 500000 a plan may have (raise leg_spacing_m)"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(
        Messages(Load(WithReference(std::string("reference:\n  type: waypoints\n") + c.lines))),
        std::vector<std::string>{At(c.line, c.column, c.message)});
  }
}

// a path drawn from a family: its waypoints are the generator's, and it is either that or
// waypoints_m, with ranges the generator needs
TEST(ScenarioLoaderTest, WaypointsDrawnFromAPathFamily) {
  const LoadResult ok =
      Load(WithReference("reference:\n"
                         "  type: waypoints\n"
                         "  path_family: {family: lane_change, path_seed: 7}\n"));
  ASSERT_TRUE(ok.scenario) << ::testing::PrintToString(Messages(ok));
  PathFamily f;
  f.family = PathFamilyKind::kLaneChange;
  f.path_seed = 7;
  EXPECT_EQ(ok.scenario->reference.waypoints_m, PathFamilyWaypoints(f));
  EXPECT_EQ(Messages(Load(WithReference("reference:\n"
                                        "  type: waypoints\n"
                                        "  waypoints_m: [[0, 0], [1, 0]]\n"
                                        "  path_family: {family: turns}\n"))),
            std::vector<std::string>{At(9, 16,
                                        "reference.path_family: give waypoints_m or "
                                        "path_family, not both (waypoints_m at 8:16)")});
  EXPECT_EQ(Messages(Load(WithReference(
                "reference:\n"
                "  type: waypoints\n"
                "  path_family: {family: loop, legs: 0, leg_m: [3, 1], change_deg: [10, 95]}\n"))),
            (std::vector<std::string>{
                At(8, 25,
                   "reference.path_family.family: must be one of turns, lane_change, "
                   "figure_eight (got loop)"),
                At(8, 37, "reference.path_family.legs: must be a whole number in [1, 100] (got 0)"),
                At(8, 47,
                   "reference.path_family.leg_m: must be [min, max] with min <= max <= "
                   "1000 (got [3, 1])"),
                At(8, 67,
                   "reference.path_family.change_deg: must be [min, max] with min <= max "
                   "<= 89 (got [10, 95])"),
            }));
}

TEST(ScenarioLoaderTest, MissingModelFile) {
  const std::string yaml =
      "name: t\n"
      "duration_s: 10\n"
      "robot:\n"
      "  backend: kinematic\n"
      "  model: nope.yaml\n" +
      std::string(kWaypoints) + "controller: {type: stsmc}\n";
  EXPECT_EQ(Messages(Load(yaml)),
            std::vector<std::string>{At(
                5, 10,
                "robot.model: cannot read " + kData + "/nope.yaml: no such file (got nope.yaml)")});
}

TEST(ScenarioLoaderTest, ModelFileErrorsNameTheModelFile) {
  const std::string yaml =
      "name: t\n"
      "duration_s: 10\n"
      "robot:\n"
      "  backend: kinematic\n"
      "  model: model_bad.yaml\n" +
      std::string(kWaypoints) + "controller: {type: stsmc}\n";
  const std::string model = kData + "/model_bad.yaml";
  EXPECT_EQ(Messages(Load(yaml)),
            (std::vector<std::string>{
                model + ":2:1: track_m: missing required key",
                model + ":3:10: mass_kg: must be > 0 (got -1)",
                model + ":16:1: wheel_radius: unknown key (did you mean \"wheel_radius_m\"?)"}));
}

// the engines' chassis is the robot less its wheels and caster (1.2 kg here)
TEST(ScenarioLoaderTest, ModelLighterThanItsWheelsIsRefused) {
  const std::string yaml =
      "name: t\n"
      "duration_s: 10\n"
      "robot:\n"
      "  backend: bullet\n"
      "  model: model_light.yaml\n" +
      std::string(kWaypoints) + "controller: {type: stsmc}\n";
  EXPECT_EQ(
      Messages(Load(yaml)),
      std::vector<std::string>{kData + "/model_light.yaml:7:10: mass_kg: must be more than the two "
                                       "wheels and the caster, 2 wheel_mass_kg + caster_mass_kg = "
                                       "1.2 kg (got 1)"});
}

TEST(ScenarioLoaderTest, MalformedYamlReportsParserMark) {
  EXPECT_EQ(Messages(Load("name: t\nduration_s: [1, 2\nrobot: {}\n")),
            std::vector<std::string>{At(3, 6, "malformed YAML: end of sequence flow not found")});
}

TEST(ScenarioLoaderTest, MissingScenarioFile) {
  EXPECT_EQ(Messages(LoadScenario(kData + "/nope.yaml")),
            std::vector<std::string>{kData + "/nope.yaml:1:1: cannot read file: no such file"});
}

// a scenario naming a CSV file in tests/data
std::string WithCsv(std::string_view csv) {
  return WithReference("reference: {type: csv, file: " + std::string(csv) + "}\n");
}

// a CSV reference's errors name the position, never the content: a file the user may not show
// (a key, /etc/shadow) named as a reference is not echoed
TEST(ScenarioLoaderTest, CsvErrorsNeverEchoTheFile) {
  const LoadResult result = Load(WithCsv("model_light.yaml"));
  ASSERT_FALSE(result.errors.empty());
  for (const std::string& m : Messages(result)) {
    for (const char* text : {"Pioneer", "mass", "wheel", "0.5", "#"}) {
      EXPECT_EQ(m.find(text, m.find(": ", m.find(".yaml:")) + 2), std::string::npos) << m;
    }
  }
  EXPECT_EQ(Messages(result).front(),
            kData +
                "/model_light.yaml:1:1: header: expected t_s,x_m,y_m,theta_rad,v_mps,w_radps "
                "(line 1 is something else)");
}

TEST(ScenarioLoaderTest, CsvBadHeader) {
  const std::string csv = kData + "/reference_bad_header.csv";
  EXPECT_EQ(Messages(Load(WithCsv("reference_bad_header.csv"))),
            std::vector<std::string>{
                csv + ":1:1: header: expected t_s,x_m,y_m,theta_rad,v_mps,w_radps (line 1 is "
                      "something else)"});
}

TEST(ScenarioLoaderTest, CsvBadNumbers) {
  const std::string csv = kData + "/reference_bad_number.csv";
  EXPECT_EQ(Messages(Load(WithCsv("reference_bad_number.csv"))),
            (std::vector<std::string>{
                csv + ":3:7: y_m: expected a number (the field is not one)",
                csv + ":3:17: w_radps: must be finite (the field is a NaN or an infinity)"}));
}

TEST(ScenarioLoaderTest, CsvTimesMustIncrease) {
  const std::string csv = kData + "/reference_time_backwards.csv";
  EXPECT_EQ(Messages(Load(WithCsv("reference_time_backwards.csv"))),
            (std::vector<std::string>{
                csv + ":4:1: t_s: times must be strictly increasing (got 1 after 1)",
                csv + ":5:1: t_s: times must be strictly increasing (got 0.5 after 1)"}));
}

TEST(ScenarioLoaderTest, ReportsEveryErrorInFileOrder) {
  // formation comes last in the file but is read before the controller
  const std::string yaml =
      "name: bad name\n"
      "duration_s: -1\n"
      "robot:\n"
      "  backend: kinematic\n"
      "  model: ../../models/pioneer3dx.yaml\n"
      "  colour: red\n"
      "reference:\n"
      "  type: waypoints\n"
      "  waypoints_m: [[0, 0]]\n"
      "controller:\n"
      "  d_m: .nan\n"
      "  ke: [1, 2, 3]\n"
      "formation: {Lh_d_m: -1}\n";
  const LoadResult result = Load(yaml);
  EXPECT_FALSE(result.scenario.has_value());
  EXPECT_EQ(
      Messages(result),
      (std::vector<std::string>{
          At(1, 7, "name: must match [A-Za-z0-9_.-]+ (got bad name)"),
          At(2, 13, "duration_s: must be > 0 (got -1)"), At(6, 3, "robot.colour: unknown key"),
          At(9, 16, "reference.waypoints_m: expected at least 2 points (got 1 item)"),
          At(11, 3, "controller.type: missing required key"),
          At(11, 8, "controller.d_m: must be finite (got .nan)"),
          At(12, 7, "controller.ke: expected a list of 2 numbers (got 3 items)"),
          At(13, 21, "formation.Lh_d_m: must be >= 0 (got -1)")}));
}

TEST(ScenarioLoaderTest, SetOverridesApplyBeforeValidation) {
  const LoadResult result =
      Load(WithController(""), {"controller.k[1]=0.2", "controller.period_s=0.05",
                                "controller.type=smc", "metrics.transient_s=5"});
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  EXPECT_EQ(result.scenario->controller.k[1], 0.2);
  EXPECT_EQ(result.scenario->controller.k[0], ControllerConfig{}.k[0]);
  EXPECT_EQ(result.scenario->controller.period_s, 0.05);
  EXPECT_EQ(result.scenario->controller.type, "smc");
  EXPECT_EQ(result.scenario->metrics.transient_s, 5.0);
  // the effective YAML holds the overrides and loads to the same scenario
  const LoadResult again = Load(result.effective_yaml);
  ASSERT_TRUE(again.errors.empty()) << result.effective_yaml;
  EXPECT_EQ(again.scenario->controller.type, "smc");
  EXPECT_EQ(again.scenario->controller.period_s, 0.05);
  EXPECT_EQ(again.scenario->metrics.transient_s, 5.0);
}

TEST(ScenarioLoaderTest, SetOverrideIndexesIntoLists) {
  const LoadResult result =
      Load(WithController("  k: [0.05, 0.1, 0.004, 0.005]\n"), {"controller.k[1]=0.2"});
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  EXPECT_EQ(result.scenario->controller.k, (std::array<double, 4>{0.05, 0.2, 0.004, 0.005}));
}

TEST(ScenarioLoaderTest, SetBadValueReportedAgainstSet) {
  EXPECT_EQ(Messages(Load(WithController(""), {"controller.period_s=-1"})),
            std::vector<std::string>{"--set:1:21: controller.period_s: must be > 0 (got -1)"});
  EXPECT_EQ(
      Messages(Load(WithController(""), {"controller.d_m=0.1", "controller.ke=1"})),
      std::vector<std::string>{"--set:2:15: controller.ke: expected a list of 2 numbers (got 1)"});
}

TEST(ScenarioLoaderTest, SetOnMapRejected) {
  EXPECT_EQ(Messages(Load(WithController(""), {"controller=smc"})),
            std::vector<std::string>{
                "--set:1:1: controller: cannot override a map with a single value (got smc)"});
}

TEST(ScenarioLoaderTest, SetMalformedOverride) {
  EXPECT_EQ(Messages(Load(WithController(""), {"controller.period_s"})),
            std::vector<std::string>{"--set:1:1: malformed override, expected key.path=value (got "
                                     "controller.period_s)"});
}

// a key path's size is bounded before anything is built from it (20,000 keys once took 1.2 GB)
TEST(ScenarioLoaderTest, SetKeyPathIsBounded) {
  std::string deep = "a";
  for (int i = 1; i < 33; ++i) deep += ".a";
  EXPECT_EQ(
      Messages(Load(WithController(""), {deep + "=1"})),
      std::vector<std::string>{"--set:1:1: a key path has at most 32 keys and indexes (got 33)"});
  for (int i = 33; i < 20000; ++i) deep += ".a";
  EXPECT_EQ(
      Messages(Load(WithController(""), {deep + "=1"})),
      std::vector<std::string>{"--set:1:1: a key path has at most 1000 characters (got 39999)"});
}

TEST(ScenarioLoaderTest, SetIndexOutOfRange) {
  EXPECT_EQ(Messages(Load(WithController(""), {"reference.waypoints_m[5][0]=1"})),
            std::vector<std::string>{
                "--set:1:1: reference.waypoints_m[5]: index out of range (got 5, the list has "
                "2 items)"});
}

TEST(ScenarioLoaderTest, SetFailedOverrideLeavesTreeUnchanged) {
  const LoadResult result = Load(WithController(""), {"extra.list[0]=1", "controller.k[4]=1"});
  EXPECT_EQ(Messages(result),
            (std::vector<std::string>{
                "--set:1:1: extra.list: is not a list (got nothing)",
                "--set:2:1: controller.k[4]: index out of range (got 4, the list has 4 items)"}));
  EXPECT_EQ(result.effective_yaml.find("extra"), std::string::npos);
}

TEST(ScenarioLoaderTest, SetUnknownKeyReportedAgainstSet) {
  EXPECT_EQ(
      Messages(Load(WithController("  dm: 1\n"), {"controller.bogus=1"})),
      (std::vector<std::string>{At(11, 3, "controller.dm: unknown key (did you mean \"d_m\"?)"),
                                "--set:1:1: controller.bogus: unknown key"}));
}

}  // namespace
}  // namespace twistbench

namespace twistbench {
namespace {

// the Bullet backend's keys: sensors, firmware ramps, feedback and the odometry's gyro weight
TEST(ScenarioLoaderBulletTest, LoadsBulletRobotKeys) {
  std::string yaml = std::string(kHead);
  yaml.replace(yaml.find("kinematic"), 9, "bullet");
  yaml +=
      "  firmware: {trans_accel_mps2: 0.5, rot_vel_max_radps: 2}\n"
      "  sensors: {gyro_rate_hz: 200, gyro_noise_std_radps: 0.001, gyro_bias_radps: -0.002}\n";
  yaml += std::string(kWaypoints) +
          "controller:\n  type: stsmc\n  feedback: ground_truth\n  odometry: {gyro_weight: 0.25}\n";
  const LoadResult r = Load(yaml);
  ASSERT_TRUE(r.errors.empty()) << r.errors.front().Format();
  const Scenario& s = *r.scenario;
  EXPECT_EQ(s.robot.backend, BackendType::kBullet);
  // the map overrides two of the model's firmware limits and keeps the others
  EXPECT_FALSE(s.robot.firmware.ideal);
  EXPECT_EQ(s.robot.firmware.limits.trans_accel_mps2, 0.5);
  EXPECT_EQ(s.robot.firmware.limits.rot_vel_max_radps, 2.0);
  EXPECT_EQ(s.robot.firmware.limits.trans_decel_mps2, s.robot.model.firmware.trans_decel_mps2);
  EXPECT_EQ(s.robot.firmware.limits.rot_accel_radps2, 1.745);
  EXPECT_EQ(s.robot.firmware.limits.cycle_s, 0.005);
  EXPECT_EQ(s.robot.sensors.gyro_rate_hz, 200.0);
  EXPECT_EQ(s.robot.sensors.gyro_noise_std_radps, 0.001);
  EXPECT_EQ(s.robot.sensors.gyro_bias_radps, -0.002);
  EXPECT_EQ(s.feedback, FeedbackSource::kGroundTruth);
  EXPECT_EQ(s.odometry_gyro_weight, 0.25);
  EXPECT_EQ(s.robot.model.gear_ratio, 38.3);
  EXPECT_EQ(s.robot.model.motor_rotor_inertia_kgm2, 6e-6);
}

TEST(ScenarioLoaderBulletTest, FeedbackAndOdometryErrors) {
  const LoadResult r = Load(WithController("  feedback: gps\n  odometry: {gyro_weight: 1.5}\n"));
  EXPECT_EQ(
      Messages(r),
      (std::vector<std::string>{
          At(11, 13, "controller.feedback: must be one of odometry, ground_truth, none (got gps)"),
          At(12, 27, "controller.odometry.gyro_weight: must be in [0, 1] (got 1.5)")}));
}

TEST(ScenarioLoaderBulletTest, SensorErrors) {
  std::string head = std::string(kHead);
  head.replace(head.find("kinematic"), 9, "bullet   ");
  const LoadResult r = LoadScenarioFromString(
      head + "  sensors: {gyro_rate_hz: 0, gyro_noise_std_radps: -1, gyro_bais_radps: 0}\n" +
          std::string(kWaypoints).substr(0) + "controller:\n  type: stsmc\n",
      kFile);
  EXPECT_EQ(
      Messages(r),
      (std::vector<std::string>{
          At(6, 27, "robot.sensors.gyro_rate_hz: must be > 0 (got 0)"),
          At(6, 52, "robot.sensors.gyro_noise_std_radps: must be >= 0 (got -1)"),
          At(6, 56,
             "robot.sensors.gyro_bais_radps: unknown key (did you mean \"gyro_bias_radps\"?)")}));
}

// the firmware: the model's limits by default on every simulated backend, `ideal` for none
TEST(ScenarioLoaderFirmwareTest, DefaultsToTheModelsFirmware) {
  const LoadResult r = Load(WithController(""));
  ASSERT_TRUE(r.errors.empty()) << r.errors.front().Format();
  const FirmwareSpec& f = r.scenario->robot.firmware;
  EXPECT_FALSE(f.ideal);
  // models/pioneer3dx.yaml
  EXPECT_EQ(f.limits.trans_accel_mps2, 0.3);
  EXPECT_EQ(f.limits.trans_decel_mps2, 0.3);
  EXPECT_EQ(f.limits.rot_accel_radps2, 1.745);
  EXPECT_EQ(f.limits.rot_decel_radps2, 1.745);
  EXPECT_EQ(f.limits.trans_vel_max_mps, 1.0);
  EXPECT_EQ(f.limits.rot_vel_max_radps, 1.745);
}

TEST(ScenarioLoaderFirmwareTest, IdealAndItsErrors) {
  const LoadResult ideal = Load(WithController(""), {"robot.firmware=ideal"});
  ASSERT_TRUE(ideal.errors.empty()) << ideal.errors.front().Format();
  EXPECT_TRUE(ideal.scenario->robot.firmware.ideal);
  std::string yaml = std::string(kHead) + "  firmware: perfect\n" + std::string(kWaypoints) +
                     "controller: {type: stsmc}\n";
  EXPECT_EQ(Messages(Load(yaml)),
            (std::vector<std::string>{
                At(6, 13,
                   "robot.firmware: expected ideal or a map of trans_accel_mps2, "
                   "trans_decel_mps2, rot_accel_radps2, rot_decel_radps2, trans_vel_max_mps, "
                   "rot_vel_max_radps (got perfect)")}));
  yaml = std::string(kHead) + "  firmware: {rot_accel_radps2: 0, trans_vel_max: 1}\n" +
         std::string(kWaypoints) + "controller: {type: stsmc}\n";
  EXPECT_EQ(
      Messages(Load(yaml)),
      (std::vector<std::string>{At(6, 32, "robot.firmware.rot_accel_radps2: must be > 0 (got 0)"),
                                At(6, 35, "robot.firmware.trans_vel_max: unknown key")}));
}

TEST(ScenarioLoaderFirmwareTest, TheOldRampSwitchSaysWhatReplacedIt) {
  const std::string yaml = std::string(kHead) + "  firmware_accel_limits: true\n" +
                           std::string(kWaypoints) + "controller: {type: stsmc}\n";
  EXPECT_EQ(Messages(Load(yaml)),
            (std::vector<std::string>{
                At(6, 26,
                   "robot.firmware_accel_limits: replaced by robot.firmware: the real firmware's "
                   "ramps and caps are the default on every backend; write `firmware: ideal` for "
                   "none, or a map of trans_accel_mps2, rot_accel_radps2, ... to change them (got "
                   "true)")}));
}

// MuJoCo's contact friction is isotropic: a model whose tyres grip differently along the axle
// is refused on it, at the model file's key, and accepted on Bullet
TEST(ScenarioLoaderFirmwareTest, AnisotropicTyresAreRefusedOnMujoco) {
  std::ifstream in(kSourceDir + "/models/pioneer3dx.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string model = text.str();
  const std::string key = "wheel_lateral_friction: 0.9";
  const std::size_t at = model.find(key);
  ASSERT_NE(at, std::string::npos);
  model.replace(at, key.size(), "wheel_lateral_friction: 0.5");
  const int line = static_cast<int>(std::count(model.begin(), model.begin() + at, '\n')) + 1;
  const std::string file = ::testing::TempDir() + "twistbench_anisotropic.yaml";
  std::ofstream(file) << model;
  std::string yaml = std::string(kHead) + std::string(kWaypoints) + "controller: {type: stsmc}\n";
  yaml.replace(yaml.find("../../models/pioneer3dx.yaml"), 28, file);
  yaml.replace(yaml.find("kinematic"), 9, "mujoco");
  EXPECT_EQ(Messages(Load(yaml)),
            (std::vector<std::string>{fmt::format(
                "{}:{}:25: wheel_lateral_friction: must equal wheel_friction (0.9) with "
                "robot.backend: mujoco, whose contact friction is isotropic (got 0.5)",
                file, line)}));
  yaml.replace(yaml.find("mujoco"), 6, "bullet");
  EXPECT_TRUE(Messages(Load(yaml)).empty());
  std::filesystem::remove(file);
}

// keys a backend cannot honour are refused, never ignored
// the backends' table (generated from the folders: backend_types.hpp): one row per BackendType,
// names distinct, each named by its own name; an engine is simulated; the loader's choices are the
// table's
TEST(BackendTraitsTest, OneRowPerBackendAndTheLoaderOffersEach) {
  std::set<int> types;
  std::set<std::string> names;
  std::string choices;
  for (const BackendTraits& t : kBackendTraits) {
    EXPECT_TRUE(types.insert(static_cast<int>(t.type)).second) << t.name;
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_EQ(&TraitsOf(t.type), &t) << t.name;
    EXPECT_TRUE(BackendTakes(schema::Backends::Named(t.name), t.type)) << t.name;
    if (IsPhysicsEngine(t.type)) {
      EXPECT_TRUE(IsSimulated(t.type)) << t.name;
    }
    if (!choices.empty()) choices += ", ";
    choices += t.name;
  }
  // the values of BackendType are 0, 1, ...: every one has its row
  EXPECT_EQ(*types.rbegin() + 1, static_cast<int>(types.size()));
  const std::string yaml =
      "name: t\nduration_s: 1\nrobot: {backend: webots, model: ../../models/pioneer3dx.yaml}\n"
      "reference: {type: waypoints, waypoints_m: [[0, 0], [1, 0]]}\ncontroller: {type: stsmc}\n";
  EXPECT_EQ(Messages(Load(yaml)),
            std::vector<std::string>{
                At(3, 18, "robot.backend: must be one of " + choices + " (got webots)")});
}

TEST(ScenarioLoaderFirmwareTest, BackendKeysTheBackendCannotHonourAreRefused) {
  const std::string sensors = std::string(kHead) + "  sensors: {gyro_rate_hz: 200}\n" +
                              std::string(kWaypoints) + "controller: {type: stsmc}\n";
  EXPECT_EQ(
      Messages(Load(sensors)),
      (std::vector<std::string>{At(
          6, 12,
          "robot.sensors: only with robot.backend: " + BackendsTaking(schema::Backends::Engines()) +
              " (got a map with robot.backend: kinematic): the kinematic robot's sensors "
              "are ideal, a "
              "real robot's its own")}));
  const std::string bullet = std::string(kHead) + "  bullet: {solver_iterations: 20}\n" +
                             std::string(kWaypoints) + "controller: {type: stsmc}\n";
  EXPECT_EQ(
      Messages(Load(bullet)),
      (std::vector<std::string>{At(6, 11,
                                   "robot.bullet: only with robot.backend: bullet (got a map with "
                                   "robot.backend: kinematic)")}));
  std::string on_mujoco = bullet;
  on_mujoco.replace(on_mujoco.find("kinematic"), 9, "mujoco");
  EXPECT_EQ(
      Messages(Load(on_mujoco)),
      (std::vector<std::string>{At(6, 11,
                                   "robot.bullet: only with robot.backend: bullet (got a map with "
                                   "robot.backend: mujoco)")}));
  std::string on_bullet = bullet;
  on_bullet.replace(on_bullet.find("kinematic"), 9, "bullet");
  const LoadResult loaded = Load(on_bullet);
  ASSERT_TRUE(loaded.scenario.has_value()) << Messages(loaded).front();
  EXPECT_EQ(loaded.scenario->robot.bullet.solver_iterations, 20);
  EXPECT_EQ(Messages(Load(on_bullet, {"robot.bullet.solver_iterations=0"})),
            (std::vector<std::string>{"--set:1:32: robot.bullet.solver_iterations: must be a whole "
                                      "number in [1, 1000] (got 0)"}));
  std::string arcos = std::string(kHead) + "  arcos: {port: 8101}\n  firmware: ideal\n" +
                      std::string(kWaypoints) + "controller: {type: stsmc}\n";
  arcos.replace(arcos.find("kinematic"), 9, "arcos    ");
  EXPECT_EQ(Messages(Load(arcos)),
            (std::vector<std::string>{
                At(7, 13,
                   "robot.firmware: a real robot's firmware always ramps: ideal is for "
                   "simulated backends only (got ideal with robot.backend: arcos)")}));
}

TEST(ScenarioLoaderTest, LostLimits) {
  const LoadResult r =
      Load(WithController(""), {"limits.lost_Lh_e_m=0.5", "limits.lost_after_s=2"});
  ASSERT_TRUE(r.errors.empty()) << r.errors.front().Format();
  EXPECT_EQ(r.scenario->limits.lost_Lh_e_m, 0.5);
  EXPECT_EQ(r.scenario->limits.lost_after_s, 2.0);
  const LoadResult d = Load(WithController(""));
  EXPECT_EQ(d.scenario->limits.lost_Lh_e_m, 1.0);
  EXPECT_EQ(d.scenario->limits.lost_after_s, 5.0);
  EXPECT_EQ(Messages(Load(WithController(""), {"limits.lost_Lh_e_m=0"})),
            std::vector<std::string>{"--set:1:20: limits.lost_Lh_e_m: must be > 0 (got 0)"});
}

// hostile documents end in a file:line:col error, not a crash or a hang: a recursive alias is
// a cycle (it overflowed the stack), aliases of aliases multiply (2.8 GB, then an abort)
TEST(ScenarioLoaderLimitsTest, RecursiveAliasesAndAliasBombsAreRefused) {
  EXPECT_EQ(Messages(Load("a: &a [*a]\n")),
            std::vector<std::string>{At(1, 4,
                                        "a[0][0][0][0][0][0][0][0][0][0][0][0][0]...: nested "
                                        "deeper than 64 levels (a recursive alias?)")});
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    bomb += fmt::format("a{}: &a{} [", i, i);
    for (int k = 0; k < 10; ++k) bomb += fmt::format("{}*a{}", k ? ", " : "", i - 1);
    bomb += "]\n";
  }
  const std::vector<std::string> m = Messages(Load(bomb));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NE(m[0].find("the document expands to more than 200000 nodes"), std::string::npos) << m[0];
}

// the files a scenario names are regular files of a bounded size: /dev/zero grew to 2 GB, a
// FIFO blocked for ever
TEST(ScenarioLoaderLimitsTest, NamedFilesMustBeRegularFiles) {
  const std::string fifo = ::testing::TempDir() + "twistbench_model_fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(Messages(Load(WithController(""), {"robot.model=" + fifo})),
            std::vector<std::string>{"--set:1:13: robot.model: cannot read " + fifo +
                                     ": is not a regular file (got " + fifo + ")"});
  std::filesystem::remove(fifo);
  EXPECT_EQ(Messages(Load(WithController(""), {"robot.model=/dev/zero"})),
            std::vector<std::string>{"--set:1:13: robot.model: cannot read /dev/zero: is not a "
                                     "regular file (got /dev/zero)"});
}

// every size-driving key is bounded at load time (docs/limits.md): each of these once ran
// wrong (0 physics steps and `ok`), for an hour, into gigabytes, or into an abort
TEST(ScenarioLoaderLimitsTest, WorkIsBoundedAtLoadTime) {
  const auto one = [](const std::string& set) {
    const std::vector<std::string> m = Messages(Load(WithController(""), {set}));
    return m.size() == 1 ? m[0] : fmt::format("got {} messages", m.size());
  };
  EXPECT_EQ(one("physics_rate_hz=42949672960"),
            "--set:1:17: physics_rate_hz: must be in [1, 100000] (got 42949672960)");
  EXPECT_EQ(one("reference.ds_m=1e-300"),
            "--set:1:16: reference.ds_m: must be in [0.0001, 1] (got 1e-300)");
  EXPECT_EQ(one("duration_s=1e6"),
            "--set:1:12: duration_s: duration_s / controller.period_s = 1e+07 periods, more than "
            "the 1e+06 a run keeps (got 1e6)");
  EXPECT_EQ(one("metrics.transient_s=10"),
            "--set:1:21: metrics.transient_s: must be below duration_s = 10 (got 10)");
  EXPECT_EQ(one("snapshots.every_s=0.0001"),
            "--set:1:19: snapshots.every_s: asks for 100001 images, more than 10000 (got 0.0001)");
  EXPECT_NE(one("reference.waypoints_m[1][0]=1e308")
                .find("reference.waypoints_m[1]: each coordinate must be in [-1e+06, 1e+06] m"),
            std::string::npos);
  // a 1000 km leg at 0.1 mm: 1e10 samples of a plan (bad_alloc, or minutes) refused at load
  const std::vector<std::string> path = Messages(
      Load(WithController(""), {"reference.waypoints_m[1][0]=1e6", "reference.ds_m=1e-4"}));
  ASSERT_EQ(path.size(), 1u);
  EXPECT_NE(path[0].find("--set:2:16: reference.ds_m: the path is "), std::string::npos) << path[0];
  EXPECT_NE(path[0].find("more than the 500000 a plan may have (raise ds_m)"), std::string::npos)
      << path[0];
  EXPECT_EQ(Messages(Load(WithController(""), {"reference.waypoints_m[1][0]=1e3"})).size(), 0u);
  // 1e5 s at 10 kHz: 1e9 steps
  const std::vector<std::string> steps =
      Messages(Load(WithController(""), {"duration_s=1e5", "physics_rate_hz=10000"}));
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NE(steps[0].find("duration_s x physics_rate_hz = 1e+09 physics steps, more than the "
                          "2e+08 a run may take"),
            std::string::npos)
      << steps[0];
}

// a message quotes at most 40 characters of a file, escaped, and a CSV's not at all
TEST(ScenarioLoaderLimitsTest, MessagesQuoteShortEscapedExcerpts) {
  const std::string csv = ::testing::TempDir() + "twistbench_long.csv";
  std::ofstream(csv) << std::string(300, 'A') << "\x01\n";
  const std::vector<std::string> m = Messages(LoadScenarioFromString(
      std::string(kHead) + "reference: {type: csv, file: " + csv + "}\ncontroller: {type: stsmc}\n",
      kFile));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], csv +
                      ":1:1: header: expected t_s,x_m,y_m,theta_rad,v_mps,w_radps (line 1 is "
                      "something else)");
  EXPECT_EQ(yaml_read::Excerpt("a\tb\xff"), "a\\x09b\\xff");
  std::filesystem::remove(csv);
}

}  // namespace
}  // namespace twistbench

// ---------------------------------------------------------------------------------------------
// A map is read by the archive with the map that holds it, key by key: a new map of the file is
// its struct and one line in its parent's Serialize, with no reader of its own; a map the
// loader reads (`own_reader`) is left to it.
// ---------------------------------------------------------------------------------------------
#include "sim/config/schema_archive.hpp"

namespace twistbench {
namespace {

struct ProbeInner {
  double a_m = 1.0;
  int n = 2;
  template <typename Archive>
  void Serialize(Archive& a) {
    a.Visit(schema::F(a_m, {.key = "a_m", .unit = "m", .rule = schema::Rule::kPositive}));
    a.Visit(schema::F(n, {.key = "n", .lo = 0, .hi = 9}));
  }
};

struct ProbeOuter {
  double x = 0.0;
  ProbeInner inner;
  std::optional<ProbeInner> maybe;
  std::optional<ProbeInner> absent;
  ProbeInner theirs;
  template <typename Archive>
  void Serialize(Archive& a) {
    a.Visit(schema::F(x, {.key = "x"}));
    a.Visit(schema::F(inner, {.key = "inner", .need = schema::Need::kRequired}));
    a.Visit(schema::F(maybe, {.key = "maybe"}));
    a.Visit(schema::F(absent, {.key = "absent"}));
    a.Visit(schema::F(theirs, {.key = "theirs", .read_by = schema::ReadBy::kOwnReader}));
  }
};

std::vector<std::string> ReadProbe(const std::string& yaml, ProbeOuter& out) {
  yaml_read::ErrorList errors;
  const auto tree = yaml_read::ParseYaml(yaml, "probe.yaml", errors);
  EXPECT_TRUE(tree.has_value());
  if (tree) {
    const yaml_read::MapReader top(errors, *tree, "", yaml_read::KnownKeys<ProbeOuter>());
    yaml_read::ReadNumbersOf(top, out);
  }
  std::vector<std::string> messages;
  for (const ConfigError& e : errors.errors()) messages.push_back(e.Format());
  std::sort(messages.begin(), messages.end());
  return messages;
}

TEST(SchemaArchiveTest, AMapIsReadWithTheMapThatHoldsIt) {
  ProbeOuter out;
  EXPECT_EQ(ReadProbe("x: 3\ninner: {a_m: 2, n: 5}\nmaybe: {n: 7}\ntheirs: {a_m: 7}\n", out),
            std::vector<std::string>{});
  EXPECT_EQ(out.x, 3.0);
  EXPECT_EQ(out.inner.a_m, 2.0);
  EXPECT_EQ(out.inner.n, 5);
  ASSERT_TRUE(out.maybe.has_value());
  EXPECT_EQ(out.maybe->a_m, 1.0);  // its default
  EXPECT_EQ(out.maybe->n, 7);
  EXPECT_FALSE(out.absent.has_value());
  EXPECT_EQ(out.theirs.a_m, 1.0);  // the loader's to read
}

TEST(SchemaArchiveTest, AMapsKeysGetTheirMessagesAtTheirPath) {
  ProbeOuter out;
  EXPECT_EQ(ReadProbe("inner: {a_m: -1, m: 1}\nmaybe: 4\n", out),
            (std::vector<std::string>{"probe.yaml:1:14: inner.a_m: must be > 0 (got -1)",
                                      "probe.yaml:1:18: inner.m: unknown key (did you mean \"n\"?)",
                                      "probe.yaml:2:8: maybe: expected a map (got 4)"}));
  EXPECT_EQ(out.inner.a_m, 1.0);
  EXPECT_FALSE(out.maybe.has_value());
  EXPECT_EQ(ReadProbe("x: 1\n", out),
            std::vector<std::string>{"probe.yaml:1:1: inner: missing required key"});
}

}  // namespace
}  // namespace twistbench
