#include "sim/loader/disturbance_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/disturbances/wrench.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/loader/yaml_tree.hpp"
#include "sim/scenario/disturbance.hpp"

namespace twistbench {
namespace {

using testing::At;
using testing::kData;
using testing::kSourceDir;
using testing::Messages;
using yaml_read::Profile;
const std::string& kFile = testing::kInlineFile;

// a valid 60 s scenario on `backend` (lines 1-10) followed by `tail` from line 11
std::string WithTail(std::string_view backend, std::string_view tail) {
  return "name: t\n"
         "duration_s: 60\n"
         "robot:\n"
         "  backend: " +
         std::string(backend) +
         "\n"
         "  model: ../../models/pioneer3dx.yaml\n"
         "reference:\n"
         "  type: waypoints\n"
         "  waypoints_m: [[0, 0], [1, 0]]\n"
         "controller:\n"
         "  type: stsmc\n" +
         std::string(tail);
}

// one disturbance entry written at line 12, column 5
std::string WithEntry(std::string_view backend, std::string_view entry) {
  return WithTail(backend, "disturbances:\n  - " + std::string(entry) + "\n");
}

LoadResult Load(std::string_view yaml) { return LoadScenarioFromString(yaml, kFile); }

// every type, one entry each (lines 12-33 of WithTail(bullet, ...))
constexpr std::string_view kEveryType =
    "disturbances:\n"
    "  - {type: force, start_s: 20, duration_s: 0.2, profile: pulse, frame: world, force_n: [0, "
    "40, 0], point_m: [0, 0, 0.16]}\n"
    "  - {type: force, start_s: 20, profile: impulse, impulse_ns: [0, 8, 0]}\n"
    "  - {type: force, profile: sine, force_n: [5, 0, 0], frequency_hz: 0.5, phase_deg: 90}\n"
    "  - {type: force, profile: random, force_n: [3, 3, 0], cutoff_hz: 2}\n"
    "  - {type: torque, profile: constant, torque_nm: [0, 0, 0.5], frame: body}\n"
    "  - {type: friction_patch, polygon_m: [[2, -1], [4, -1], [4, 1], [2, 1]], friction: 0.2, "
    "lateral_friction: 0.3}\n"
    "  - {type: ramp, at_m: [5, 0], heading_deg: 90, width_m: 2, height_m: 0.05, run_m: 1, top_m: "
    "1.5}\n"
    "  - {type: bump, at_m: [6, 2], heading_deg: -90, length_m: 0.05, width_m: 1, height_m: 0.01}\n"
    "  - {type: payload, start_s: 10, mass_kg: 5, offset_m: [-0.1, 0, 0.25]}\n"
    "  - {type: motor_torque_scale, wheel: right, scale: 0.5}\n"
    "  - {type: motor_failure, wheel: left, start_s: 30}\n"
    "  - {type: motor_dead_zone, wheel: both, dead_zone_v: 0.5}\n"
    "  - {type: backlash, wheel: both, backlash_deg: 2}\n"
    "  - {type: command_delay, periods: 2, jitter_s: 0.02}\n"
    "  - {type: command_drop, probability: 0.1}\n"
    "  - {type: velocity_input, v_bias_mps: 0.05, w_bias_radps: 0.02, v_amplitude_mps: 0, "
    "w_amplitude_radps: 0.1, frequency_hz: 0.2, phase_deg: 45}\n"
    "  - {type: encoder_noise, wheel: both, std_ticks: 50}\n"
    "  - {type: encoder_slip, wheel: right, fraction: 0.05}\n"
    "  - {type: gyro_bias, bias_radps: 0.001}\n"
    "  - {type: gyro_drift, drift_radps_per_s: 1e-5}\n"
    "  - {type: odometry_noise, wheel: left, std_fraction: 0.02}\n"
    "  - {type: encoder_scale, wheel: right, scale_error: -0.03}\n";

// an entry's own values as DisturbanceValues lists them: names and numbers
using Values = std::vector<std::pair<std::string_view, std::vector<double>>>;

Values ValuesOf(const DisturbanceSpec& d) {
  Values out;
  for (const NamedValue& v : DisturbanceValues(d)) out.emplace_back(v.name, v.numbers);
  return out;
}

double Num(auto e) { return static_cast<double>(e); }

TEST(DisturbanceLoaderTest, LoadsEveryTypeIntoItsFields) {
  const LoadResult result = Load(WithTail("bullet", kEveryType));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  const std::vector<DisturbanceSpec>& d = result.scenario->disturbances;
  ASSERT_EQ(d.size(), 22u);
  for (std::size_t i = 0; i < d.size(); ++i) EXPECT_EQ(d[i].index, static_cast<int>(i));
  // degrees become radians exactly as DegToRad computes them
  const double deg90 = DegToRad(90.0), deg45 = DegToRad(45.0);
  const double pulse = Num(Profile::kPulse), impulse = Num(Profile::kImpulse);
  const double sine = Num(Profile::kSine), noise = Num(Profile::kRandom);
  const double constant = Num(Profile::kConstant);
  const double world = Num(DisturbanceFrame::kWorld), body = Num(DisturbanceFrame::kBody);
  struct Expected {
    DisturbanceType type;
    double start_s, duration_s;
    WheelSelect wheel;
    Values values;
  };
  const double inf = INFINITY;
  const WheelSelect both = WheelSelect::kBoth;
  const Expected expected[] = {
      // a pulse: window, frame, vector, point
      {DisturbanceType::kForce,
       20,
       0.2,
       both,
       {{"profile", {pulse}},
        {"frame", {world}},
        {"force_n", {0, 40, 0}},
        {"point_m", {0, 0, 0.16}},
        {"frequency_hz", {0}},
        {"phase_deg", {0}},
        {"cutoff_hz", {1}}}},
      // an impulse: its vector, no duration
      {DisturbanceType::kForce,
       20,
       inf,
       both,
       {{"profile", {impulse}},
        {"frame", {world}},
        {"force_n", {0, 8, 0}},
        {"point_m", {0, 0, 0}},
        {"frequency_hz", {0}},
        {"phase_deg", {0}},
        {"cutoff_hz", {1}}}},
      // sine: defaults for the window and the point
      {DisturbanceType::kForce,
       0,
       inf,
       both,
       {{"profile", {sine}},
        {"frame", {world}},
        {"force_n", {5, 0, 0}},
        {"point_m", {0, 0, 0}},
        {"frequency_hz", {0.5}},
        {"phase_deg", {deg90}},
        {"cutoff_hz", {1}}}},
      {DisturbanceType::kForce,
       0,
       inf,
       both,
       {{"profile", {noise}},
        {"frame", {world}},
        {"force_n", {3, 3, 0}},
        {"point_m", {0, 0, 0}},
        {"frequency_hz", {0}},
        {"phase_deg", {0}},
        {"cutoff_hz", {2}}}},
      {DisturbanceType::kTorque,
       0,
       inf,
       both,
       {{"profile", {constant}},
        {"frame", {body}},
        {"torque_nm", {0, 0, 0.5}},
        {"frequency_hz", {0}},
        {"phase_deg", {0}},
        {"cutoff_hz", {1}}}},
      // terrain
      {DisturbanceType::kFrictionPatch,
       0,
       inf,
       both,
       {{"polygon_m", {2, -1, 4, -1, 4, 1, 2, 1}},
        {"friction", {0.2}},
        {"lateral_friction", {0.3}}}},
      {DisturbanceType::kRamp,
       0,
       inf,
       both,
       {{"at_m", {5, 0}},
        {"heading_deg", {deg90}},
        {"width_m", {2}},
        {"height_m", {0.05}},
        {"run_m", {1}},
        {"top_m", {1.5}}}},
      {DisturbanceType::kBump,
       0,
       inf,
       both,
       {{"at_m", {6, 2}},
        {"heading_deg", {-deg90}},
        {"length_m", {0.05}},
        {"width_m", {1}},
        {"height_m", {0.01}}}},
      // payload
      {DisturbanceType::kPayload, 10, inf, both, {{"mass_kg", {5}}, {"offset_m", {-0.1, 0, 0.25}}}},
      // actuators
      {DisturbanceType::kMotorTorqueScale, 0, inf, WheelSelect::kRight, {{"scale", {0.5}}}},
      {DisturbanceType::kMotorFailure, 30, inf, WheelSelect::kLeft, {}},
      {DisturbanceType::kMotorDeadZone, 0, inf, both, {{"dead_zone_v", {0.5}}}},
      {DisturbanceType::kBacklash, 0, inf, both, {{"backlash_deg", {DegToRad(2.0)}}}},
      {DisturbanceType::kCommandDelay, 0, inf, both, {{"periods", {2}}, {"jitter_s", {0.02}}}},
      {DisturbanceType::kCommandDrop, 0, inf, both, {{"probability", {0.1}}}},
      {DisturbanceType::kVelocityInput,
       0,
       inf,
       both,
       {{"v_bias_mps", {0.05}},
        {"w_bias_radps", {0.02}},
        {"v_amplitude_mps", {0}},
        {"w_amplitude_radps", {0.1}},
        {"frequency_hz", {0.2}},
        {"phase_deg", {deg45}}}},
      // sensors
      {DisturbanceType::kEncoderNoise, 0, inf, both, {{"std_ticks", {50}}}},
      {DisturbanceType::kEncoderSlip, 0, inf, WheelSelect::kRight, {{"fraction", {0.05}}}},
      {DisturbanceType::kGyroBias, 0, inf, both, {{"bias_radps", {0.001}}}},
      {DisturbanceType::kGyroDrift, 0, inf, both, {{"drift_radps_per_s", {1e-5}}}},
      {DisturbanceType::kOdometryNoise, 0, inf, WheelSelect::kLeft, {{"std_fraction", {0.02}}}},
      {DisturbanceType::kEncoderScale, 0, inf, WheelSelect::kRight, {{"scale_error", {-0.03}}}},
  };
  for (std::size_t i = 0; i < d.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(d[i].type, expected[i].type);
    EXPECT_EQ(d[i].start_s, expected[i].start_s);
    EXPECT_EQ(d[i].duration_s, expected[i].duration_s);
    EXPECT_EQ(d[i].wheel, expected[i].wheel);
    EXPECT_EQ(ValuesOf(d[i]), expected[i].values);
  }
}

// what a key left out gives: the window of the whole run, both wheels, and each type's own
// defaults (a lateral friction of NaN: the same as friction)
TEST(DisturbanceLoaderTest, DefaultsAreTheStructDefaults) {
  const LoadResult result = Load(
      WithTail("bullet",
               "disturbances:\n"
               "  - {type: force, force_n: [1, 0, 0]}\n"
               "  - {type: motor_failure}\n"
               "  - {type: friction_patch, polygon_m: [[0, 0], [1, 0], [0, 1]], friction: 0.5}\n"
               "  - {type: ramp, at_m: [1, 2], width_m: 1, height_m: 0.02, run_m: 0.5}\n"
               "  - {type: command_delay, periods: 1}\n"
               "  - {type: velocity_input}\n"));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  const std::vector<DisturbanceSpec>& d = result.scenario->disturbances;
  ASSERT_EQ(d.size(), 6u);
  for (const DisturbanceSpec& entry : d) {
    EXPECT_EQ(entry.start_s, 0.0);
    EXPECT_TRUE(std::isinf(entry.duration_s));
    EXPECT_EQ(entry.wheel, WheelSelect::kBoth);
  }
  EXPECT_EQ(ValuesOf(d[0]), (Values{{"profile", {Num(Profile::kConstant)}},
                                    {"frame", {Num(DisturbanceFrame::kWorld)}},
                                    {"force_n", {1, 0, 0}},
                                    {"point_m", {0, 0, 0}},
                                    {"frequency_hz", {0}},
                                    {"phase_deg", {0}},
                                    {"cutoff_hz", {1}}}));
  EXPECT_TRUE(ValuesOf(d[1]).empty());
  const Values patch = ValuesOf(d[2]);
  ASSERT_EQ(patch.size(), 3u);
  EXPECT_EQ(patch[2].first, "lateral_friction");
  EXPECT_TRUE(std::isnan(patch[2].second.at(0)));
  EXPECT_EQ(ValuesOf(d[3]), (Values{{"at_m", {1, 2}},
                                    {"heading_deg", {0}},
                                    {"width_m", {1}},
                                    {"height_m", {0.02}},
                                    {"run_m", {0.5}},
                                    {"top_m", {0}}}));  // no flat top
  EXPECT_EQ(ValuesOf(d[4]), (Values{{"periods", {1}}, {"jitter_s", {0}}}));
  EXPECT_EQ(ValuesOf(d[5]), (Values{{"v_bias_mps", {0}},
                                    {"w_bias_radps", {0}},
                                    {"v_amplitude_mps", {0}},
                                    {"w_amplitude_radps", {0}},
                                    {"frequency_hz", {0}},
                                    {"phase_deg", {0}}}));
  EXPECT_TRUE(IsNoOp(d[5]));
}

TEST(DisturbanceLoaderTest, StreamIsTheHashOfTheEntryText) {
  const LoadResult all = Load(WithTail("bullet", kEveryType));
  ASSERT_TRUE(all.errors.empty()) << all.errors.front().Format();
  const std::vector<DisturbanceSpec>& d = all.scenario->disturbances;

  // FNV-1a of the entry as EmitYaml writes it (the reference values of FNV-1a 64)
  EXPECT_EQ(yaml_read::Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(yaml_read::Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  yaml_read::ErrorList errors;
  const auto entry = yaml_read::ParseYaml("{type: command_drop, probability: 0.1}", "x", errors);
  ASSERT_TRUE(entry.has_value());
  EXPECT_EQ(d[14].stream, yaml_read::Fnv1a64(yaml_read::EmitYaml(*entry)));

  // every entry its own stream
  for (std::size_t i = 0; i < d.size(); ++i) {
    for (std::size_t j = i + 1; j < d.size(); ++j) EXPECT_NE(d[i].stream, d[j].stream) << i << j;
  }

  // removing entries 0-12 leaves the others' streams as they were (their index changes)
  std::string tail(kEveryType);
  for (int i = 0; i < 13; ++i) {
    const std::size_t start = tail.find("  - ");
    tail.erase(start, tail.find('\n', start) - start + 1);
  }
  const LoadResult fewer = Load(WithTail("bullet", tail));
  ASSERT_TRUE(fewer.errors.empty()) << fewer.errors.front().Format();
  const std::vector<DisturbanceSpec>& f = fewer.scenario->disturbances;
  ASSERT_EQ(f.size(), 9u);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].stream, d[i + 13].stream);
    EXPECT_EQ(f[i].index, static_cast<int>(i));
  }

  // flow or block style is the same text
  const LoadResult block = Load(WithTail("bullet",
                                         "disturbances:\n"
                                         "  - type: command_drop\n"
                                         "    probability: 0.1\n"));
  ASSERT_TRUE(block.errors.empty()) << block.errors.front().Format();
  EXPECT_EQ(block.scenario->disturbances[0].stream, d[14].stream);
}

TEST(DisturbanceLoaderTest, StreamKeyOverridesTheHash) {
  const LoadResult result =
      Load(WithTail("kinematic",
                    "disturbances:\n"
                    "  - {type: command_drop, probability: 0.1, stream: 7}\n"
                    "  - {type: encoder_noise, std_ticks: 5, stream: 18446744073709551615}\n"));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  EXPECT_EQ(result.scenario->disturbances[0].stream, 7u);
  EXPECT_EQ(result.scenario->disturbances[1].stream, 18446744073709551615ULL);
}

TEST(DisturbanceLoaderTest, IdenticalEntriesGetDistinctStreams) {
  // two identical winds must not blow in step; the first keeps the plain hash
  const LoadResult one = Load(WithTail("bullet",
                                       "disturbances:\n"
                                       "  - {type: force, profile: random, force_n: [3, 3, 0]}\n"));
  const LoadResult two = Load(WithTail("bullet",
                                       "disturbances:\n"
                                       "  - {type: force, profile: random, force_n: [3, 3, 0]}\n"
                                       "  - {type: force, profile: random, force_n: [3, 3, 0]}\n"));
  ASSERT_TRUE(one.errors.empty() && two.errors.empty());
  EXPECT_EQ(two.scenario->disturbances[0].stream, one.scenario->disturbances[0].stream);
  EXPECT_NE(two.scenario->disturbances[1].stream, two.scenario->disturbances[0].stream);
}

TEST(DisturbanceLoaderTest, LoadsParameterErrors) {
  const LoadResult result = Load(WithTail("bullet",
                                          "parameter_errors:\n"
                                          "  wheel_radius: {relative: 0.05}\n"
                                          "  track: {absolute_m: 0.01}\n"
                                          "  mass: {absolute_kg: -2}\n"
                                          "  inertia: {relative: 0.3}\n"
                                          "  d: {relative: -0.1}\n"));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  const ParameterErrors& p = result.scenario->parameter_errors;
  ASSERT_TRUE(p.wheel_radius && p.track && p.mass && p.inertia && p.d);
  EXPECT_TRUE(p.wheel_radius->relative);
  EXPECT_EQ(p.wheel_radius->value, 0.05);
  EXPECT_FALSE(p.track->relative);
  EXPECT_EQ(p.track->value, 0.01);
  EXPECT_FALSE(p.mass->relative);
  EXPECT_EQ(p.mass->value, -2.0);
  EXPECT_TRUE(p.inertia->relative);
  EXPECT_EQ(p.inertia->value, 0.3);
  EXPECT_TRUE(p.d->relative);
  EXPECT_EQ(p.d->value, -0.1);
  EXPECT_EQ(p.wheel_radius->Apply(0.1), 0.1 * 1.05);
  EXPECT_EQ(p.track->Apply(0.33), 0.33 + 0.01);
}

TEST(DisturbanceLoaderTest, NoSectionsMeansNoDisturbances) {
  const LoadResult result = Load(WithTail("kinematic", "disturbances: []\n"));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  EXPECT_TRUE(result.scenario->disturbances.empty());
  const ParameterErrors& p = result.scenario->parameter_errors;
  EXPECT_FALSE(p.wheel_radius || p.track || p.mass || p.inertia || p.d);
}

TEST(DisturbanceLoaderTest, SensorAndCommandEntriesLoadOnKinematic) {
  const LoadResult result = Load(WithTail("kinematic",
                                          "disturbances:\n"
                                          "  - {type: command_delay, periods: 1}\n"
                                          "  - {type: command_drop, probability: 0.5}\n"
                                          "  - {type: velocity_input, v_bias_mps: 0.1}\n"
                                          "  - {type: encoder_noise, std_ticks: 1}\n"
                                          "  - {type: encoder_slip, fraction: 0.1}\n"
                                          "  - {type: gyro_bias, bias_radps: 0.01}\n"
                                          "  - {type: gyro_drift, drift_radps_per_s: 0.001}\n"
                                          "parameter_errors:\n"
                                          "  wheel_radius: {absolute_m: 0.002}\n"
                                          "  track: {relative: 0.1}\n"
                                          "  d: {absolute_m: 0.05}\n"));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  EXPECT_EQ(result.scenario->disturbances.size(), 7u);
}

// one bad entry (at line 12) and the whole message it gets
struct ErrorCase {
  const char* name;
  const char* backend;
  const char* yaml;
  int line;
  int column;
  const char* message;
};

// a message naming the physics engines, "<engines>" written for the table's list of them
// ("bullet or mujoco"), so that a new engine changes no expected message
std::string WithEngines(std::string message) {
  const std::string token = "<engines>";
  if (const std::size_t at = message.find(token); at != std::string::npos) {
    message.replace(at, token.size(), BackendsTaking(schema::Backends::Engines()));
  }
  return message;
}

constexpr ErrorCase kEntryErrors[] = {
    // "frction" is one edit from friction_patch's `friction` and from encoder_slip's
    // `fraction`: the entry's own type's key is the one suggested
    {"MisspeltKeyIsToldItsOwnTypesKey", "bullet",
     "{type: friction_patch, polygon_m: [[0, 0], [1, 0], [1, 1]], friction: 0.3, frction: 0.2}", 12,
     80, "disturbances[0].frction: unknown key (did you mean \"friction\"?)"},
    {"UnknownTypeListsTheChoices", "bullet", "{type: wind}", 12, 12,
     "disturbances[0].type: must be one of backlash, bump, command_delay, command_drop, "
     "encoder_noise, encoder_scale, encoder_slip, force, friction_patch, gyro_bias, gyro_drift, "
     "motor_dead_zone, "
     "motor_failure, motor_torque_scale, odometry_noise, payload, ramp, torque, velocity_input "
     "(got wind)"},
    {"MissingType", "bullet", "{start_s: 1}", 12, 5, "disturbances[0].type: missing required key"},
    {"EntryMustBeAMap", "bullet", "force", 12, 5, "disturbances[0]: expected a map (got force)"},
    {"NegativeDuration", "bullet", "{type: gyro_bias, duration_s: -1, bias_radps: 0.1}", 12, 35,
     "disturbances[0].duration_s: must be > 0 (got -1)"},
    {"ZeroDuration", "bullet", "{type: gyro_bias, duration_s: 0, bias_radps: 0.1}", 12, 35,
     "disturbances[0].duration_s: must be > 0 (got 0)"},
    {"NegativeStart", "bullet", "{type: gyro_bias, start_s: -1, bias_radps: 0.1}", 12, 32,
     "disturbances[0].start_s: must be >= 0 (got -1)"},
    {"StartAfterTheRun", "bullet", "{type: gyro_bias, start_s: 70, bias_radps: 0.1}", 12, 32,
     "disturbances[0].start_s: starts after the run ends at 60 s (got 70)"},
    {"StartAtTheEndOfTheRun", "bullet", "{type: gyro_bias, start_s: 60, bias_radps: 0.1}", 12, 32,
     "disturbances[0].start_s: starts after the run ends at 60 s (got 60)"},
    {"PulseNeedsDuration", "bullet", "{type: force, profile: pulse, force_n: [0, 40, 0]}", 12, 5,
     "disturbances[0].duration_s: missing required key for profile pulse"},
    {"ImpulseHasNoDuration", "bullet",
     "{type: force, profile: impulse, duration_s: 0.2, impulse_ns: [0, 8, 0]}", 12, 37,
     "disturbances[0].duration_s: not used by profile impulse, which acts once at start_s"},
    {"ImpulseTakesNoForce", "bullet",
     "{type: force, profile: impulse, force_n: [0, 8, 0], impulse_ns: [0, 8, 0]}", 12, 37,
     "disturbances[0].force_n: not used by profile impulse"},
    {"ForceNeedsItsVector", "bullet", "{type: force, profile: constant}", 12, 5,
     "disturbances[0].force_n: missing required key"},
    {"FrequencyOnlyForSine", "bullet",
     "{type: force, profile: constant, force_n: [1, 0, 0], frequency_hz: 1}", 12, 58,
     "disturbances[0].frequency_hz: not used by profile constant"},
    {"SineNeedsFrequency", "bullet", "{type: torque, profile: sine, torque_nm: [0, 0, 1]}", 12, 5,
     "disturbances[0].frequency_hz: missing required key"},
    {"RandomForceIsAStandardDeviation", "bullet",
     "{type: force, profile: random, force_n: [-3, 3, 0]}", 12, 46,
     "disturbances[0].force_n[0]: must be >= 0 (got -3)"},
    {"BadProfile", "bullet", "{type: force, profile: step, force_n: [1, 0, 0]}", 12, 28,
     "disturbances[0].profile: must be one of impulse, pulse, constant, sine, random (got step)"},
    {"BadFrame", "bullet", "{type: torque, frame: robot, torque_nm: [0, 0, 1]}", 12, 27,
     "disturbances[0].frame: must be one of world, body (got robot)"},
    {"TorqueHasNoPoint", "bullet", "{type: torque, torque_nm: [0, 0, 1], point_m: [0, 0, 0]}", 12,
     42, "disturbances[0].point_m: not used by type torque"},
    {"KeyOfAnotherType", "bullet", "{type: gyro_bias, bias_radps: 0.1, wheel: left}", 12, 40,
     "disturbances[0].wheel: not used by type gyro_bias"},
    {"RampIsStatic", "bullet",
     "{type: ramp, start_s: 5, at_m: [5, 0], width_m: 2, height_m: 0.05, run_m: 1}", 12, 18,
     "disturbances[0].start_s: terrain geometry is there for the whole run (got 5)"},
    {"BumpIsStatic", "bullet",
     "{type: bump, duration_s: 5, at_m: [5, 0], length_m: 0.05, width_m: 1, height_m: 0.01}", 12,
     18, "disturbances[0].duration_s: terrain geometry is there for the whole run (got 5)"},
    {"BumpHeightPositive", "bullet",
     "{type: bump, at_m: [5, 0], length_m: 0.05, width_m: 1, height_m: 0}", 12, 70,
     "disturbances[0].height_m: must be > 0 (got 0)"},
    {"RampWidthPositive", "bullet",
     "{type: ramp, at_m: [5, 0], width_m: -2, height_m: 0.05, run_m: 1}", 12, 41,
     "disturbances[0].width_m: must be > 0 (got -2)"},
    {"PolygonNeedsThreePoints", "bullet",
     "{type: friction_patch, polygon_m: [[0, 0], [1, 0]], friction: 0.2}", 12, 39,
     "disturbances[0].polygon_m: expected at least 3 points (got 2 items)"},
    {"PolygonWithoutArea", "bullet",
     "{type: friction_patch, polygon_m: [[0, 0], [1, 0], [2, 0]], friction: 0.2}", 12, 39,
     "disturbances[0].polygon_m: region is degenerate: its area is below 1e-6 m^2 (got 0 m^2)"},
    {"PolygonMustNotCrossItself", "bullet",
     "{type: friction_patch, polygon_m: [[0, 0], [1, 1], [1, 0], [0, 1]], friction: 0.2}", 12, 39,
     "disturbances[0].polygon_m: must not intersect itself (got edge 0-1 meeting edge 2-3)"},
    {"PolygonPointsDistinct", "bullet",
     "{type: friction_patch, polygon_m: [[0, 0], [1, 0], [1, 0], [0, 1]], friction: 0.2}", 12, 56,
     "disturbances[0].polygon_m[2]: consecutive points must be distinct (got [1, 0] twice)"},
    {"FrictionPositive", "bullet",
     "{type: friction_patch, polygon_m: [[0, 0], [1, 0], [0, 1]], friction: 0}", 12, 75,
     "disturbances[0].friction: must be > 0 (got 0)"},
    {"PayloadMassPositive", "bullet", "{type: payload, mass_kg: 0}", 12, 30,
     "disturbances[0].mass_kg: must be > 0 (got 0)"},
    {"ScaleNotNegative", "bullet", "{type: motor_torque_scale, wheel: right, scale: -0.5}", 12, 53,
     "disturbances[0].scale: must be >= 0 (got -0.5)"},
    {"BadWheel", "bullet", "{type: motor_failure, wheel: front}", 12, 34,
     "disturbances[0].wheel: must be one of right, left, both (got front)"},
    {"DeadZoneNotNegative", "bullet", "{type: motor_dead_zone, dead_zone_v: -1}", 12, 42,
     "disturbances[0].dead_zone_v: must be >= 0 (got -1)"},
    {"PeriodsWholeNumber", "bullet", "{type: command_delay, periods: 1.5}", 12, 36,
     "disturbances[0].periods: expected a whole number >= 0 (got 1.5)"},
    {"JitterBelowControllerPeriod", "bullet", "{type: command_delay, periods: 0, jitter_s: 0.1}",
     12, 49, "disturbances[0].jitter_s: must be < controller.period_s = 0.1 s (got 0.1)"},
    {"ProbabilityAboveOne", "kinematic", "{type: command_drop, probability: 1.5}", 12, 39,
     "disturbances[0].probability: must be in [0, 1] (got 1.5)"},
    {"ProbabilityBelowZero", "kinematic", "{type: command_drop, probability: -0.1}", 12, 39,
     "disturbances[0].probability: must be in [0, 1] (got -0.1)"},
    {"SlipFractionBelowOne", "kinematic", "{type: encoder_slip, fraction: 1}", 12, 36,
     "disturbances[0].fraction: must be in [0, 1) (got 1)"},
    {"EncoderScaleWithinAHalf", "kinematic", "{type: encoder_scale, scale_error: -0.6}", 12, 40,
     "disturbances[0].scale_error: must be in [-0.5, 0.5] (got -0.6)"},
    {"EncoderScaleAboveAHalf", "kinematic", "{type: encoder_scale, scale_error: 0.51}", 12, 40,
     "disturbances[0].scale_error: must be in [-0.5, 0.5] (got 0.51)"},
    {"EncoderNoiseNotNegative", "kinematic", "{type: encoder_noise, std_ticks: -5}", 12, 38,
     "disturbances[0].std_ticks: must be >= 0 (got -5)"},
    {"AmplitudeNeedsFrequency", "kinematic", "{type: velocity_input, w_amplitude_radps: 0.1}", 12,
     5, "disturbances[0].frequency_hz: missing required key when an amplitude is not 0"},
    {"PhysicsOnlyOnKinematic", "kinematic", "{type: force, force_n: [0, 40, 0]}", 12, 12,
     "disturbances[0].type: needs robot.backend: <engines> (got kinematic)"},
    {"MotorFaultOnKinematic", "kinematic", "{type: motor_failure, wheel: left}", 12, 12,
     "disturbances[0].type: needs robot.backend: <engines> (got kinematic)"},
    {"AnisotropicPatchOnMujoco", "mujoco",
     "{type: friction_patch, polygon_m: [[0, 0], [1, 0], [1, 1]], friction: 0.3, "
     "lateral_friction: 0.1}",
     12, 98,
     "disturbances[0].lateral_friction: must equal friction with robot.backend: mujoco, whose "
     "contact friction is isotropic (got 0.1)"},
    {"StreamWholeNumber", "bullet", "{type: gyro_bias, bias_radps: 0.1, stream: -3}", 12, 48,
     "disturbances[0].stream: expected a whole number >= 0 (got -3)"},
};

TEST(DisturbanceLoaderTest, EachBadEntryGetsItsMessage) {
  for (const ErrorCase& c : kEntryErrors) {
    SCOPED_TRACE(c.name);
    const LoadResult result = Load(WithEntry(c.backend, c.yaml));
    EXPECT_FALSE(result.scenario.has_value());
    EXPECT_EQ(Messages(result),
              std::vector<std::string>{At(c.line, c.column, WithEngines(c.message))});
  }
}

constexpr ErrorCase kParameterErrors[] = {
    {"BothRelativeAndAbsolute", "bullet", "wheel_radius: {relative: 0.05, absolute_m: 0.002}", 12,
     17, "parameter_errors.wheel_radius: expected exactly one of relative, absolute_m (got both)"},
    {"NeitherRelativeNorAbsolute", "bullet", "track: {}", 12, 10,
     "parameter_errors.track: expected exactly one of relative, absolute_m (got neither)"},
    {"RelativeAtMinusOne", "bullet", "d: {relative: -1}", 12, 17,
     "parameter_errors.d.relative: must be > -1 so that the plant value stays positive (got -1)"},
    {"AbsoluteBeyondBelievedValue", "bullet", "track: {absolute_m: -0.5}", 12, 23,
     "parameter_errors.track.absolute_m: must be > -0.33 so that the plant value stays positive "
     "(got -0.5)"},
    // the robot weighs 9 kg, its wheels and caster 1.2 kg: the chassis takes the error
    {"MassLighterThanItsWheels", "bullet", "mass: {relative: -0.9}", 12, 20,
     "parameter_errors.mass.relative: must be > -0.866667 so that the chassis's mass (the "
     "robot's less its wheels and caster) stays positive (got -0.9)"},
    {"MassAbsoluteBelowTheChassis", "bullet", "mass: {absolute_kg: -7.8}", 12, 23,
     "parameter_errors.mass.absolute_kg: must be > -7.8 so that the chassis's mass (the robot's "
     "less its wheels and caster) stays positive (got -7.8)"},
    {"MassAbsoluteInKilograms", "bullet", "mass: {relative: 0.1, absolute_m: 1}", 12, 25,
     "parameter_errors.mass.absolute_m: unknown key (did you mean \"absolute_kg\"?)"},
    {"InertiaRelativeOnly", "bullet", "inertia: {}", 12, 12,
     "parameter_errors.inertia.relative: missing required key"},
    {"MassOnKinematic", "kinematic", "mass: {relative: 0.2}", 12, 3,
     "parameter_errors.mass: needs robot.backend: <engines> (got kinematic)"},
    {"InertiaOnKinematic", "kinematic", "inertia: {relative: 0.3}", 12, 3,
     "parameter_errors.inertia: needs robot.backend: <engines> (got kinematic)"},
    {"UnknownParameter", "bullet", "wheel_radus: {relative: 0.05}", 12, 3,
     "parameter_errors.wheel_radus: unknown key (did you mean \"wheel_radius\"?)"},
};

TEST(DisturbanceLoaderTest, EachBadParameterErrorGetsItsMessage) {
  for (const ErrorCase& c : kParameterErrors) {
    SCOPED_TRACE(c.name);
    const LoadResult result =
        Load(WithTail(c.backend, "parameter_errors:\n  " + std::string(c.yaml) + "\n"));
    EXPECT_FALSE(result.scenario.has_value());
    EXPECT_EQ(Messages(result),
              std::vector<std::string>{At(c.line, c.column, WithEngines(c.message))});
  }
}

TEST(DisturbanceLoaderTest, SectionsMustHaveTheirShape) {
  EXPECT_EQ(Messages(Load(WithTail("bullet", "disturbances: {type: force}\n"))),
            std::vector<std::string>{
                At(11, 15, "disturbances: expected a list of disturbances (got a map)")});
  EXPECT_EQ(Messages(Load(WithTail("bullet", "disturbances:\n"))),
            std::vector<std::string>{
                At(11, 1, "disturbances: expected a list of disturbances (got nothing)")});
  EXPECT_EQ(Messages(Load(WithTail("bullet", "parameter_errors: [1]\n"))),
            std::vector<std::string>{At(11, 19, "parameter_errors: expected a map (got a list)")});
}

TEST(DisturbanceLoaderTest, UnknownKeySuggestsNearestKey) {
  EXPECT_EQ(Messages(Load(WithEntry("bullet", "{type: gyro_bias, bias_rdps: 0.1}"))),
            (std::vector<std::string>{
                At(12, 5, "disturbances[0].bias_radps: missing required key"),
                At(12, 23, "disturbances[0].bias_rdps: unknown key (did you mean \"bias_radps\"?)"),
            }));
}

TEST(DisturbanceLoaderTest, ChecksAgainstAnInvalidRestAreSkipped) {
  // with no valid backend, duration or period the checks on them are not made
  const std::string yaml =
      "name: t\n"
      "duration_s: -5\n"
      "robot:\n"
      "  backend: unicycle\n"
      "  model: ../../models/pioneer3dx.yaml\n"
      "reference:\n"
      "  type: waypoints\n"
      "  waypoints_m: [[0, 0], [1, 0]]\n"
      "controller:\n"
      "  type: stsmc\n"
      "  period_s: 0\n"
      "disturbances:\n"
      "  - {type: force, start_s: 100, force_n: [1, 0, 0]}\n"
      "  - {type: command_delay, periods: 1, jitter_s: 5}\n";
  EXPECT_EQ(
      Messages(Load(yaml)),
      (std::vector<std::string>{
          At(2, 13, "duration_s: must be > 0 (got -5)"),
          At(4, 12,
             "robot.backend: must be one of " + testing::BackendChoices() + " (got unicycle)"),
          At(11, 13, "controller.period_s: must be > 0 (got 0)"),
      }));
}

TEST(DisturbanceLoaderTest, ReportsEveryErrorInFileOrder) {
  const std::string yaml = WithTail("kinematic",
                                    "disturbances:\n"
                                    "  - {type: command_drop, probability: 2}\n"
                                    "  - type: ramp\n"
                                    "    at_m: [1, 0]\n"
                                    "    width_m: 1\n"
                                    "    height_m: -0.1\n"
                                    "    run_m: 1\n"
                                    "  - {type: gyro_bias, bias_radps: 0.1, start_s: 61}\n"
                                    "parameter_errors:\n"
                                    "  inertia: {relative: -2}\n");
  EXPECT_EQ(
      Messages(Load(yaml)),
      (std::vector<std::string>{
          At(12, 39, "disturbances[0].probability: must be in [0, 1] (got 2)"),
          At(13, 11,
             WithEngines("disturbances[1].type: needs robot.backend: <engines> (got kinematic)")),
          At(16, 15, "disturbances[1].height_m: must be > 0 (got -0.1)"),
          At(18, 49, "disturbances[2].start_s: starts after the run ends at 60 s (got 61)"),
          At(20, 3,
             WithEngines(
                 "parameter_errors.inertia: needs robot.backend: <engines> (got kinematic)")),
          At(20, 23,
             "parameter_errors.inertia.relative: must be > -1 so that the plant value stays "
             "positive (got -2)"),
      }));
}

TEST(DisturbanceLoaderTest, SetOverridesReachEntries) {
  const LoadResult result =
      LoadScenarioFromString(WithEntry("kinematic", "{type: command_drop, probability: 0.1}"),
                             kFile, {"disturbances[0].probability=3"});
  EXPECT_EQ(Messages(result),
            std::vector<std::string>{
                "--set:1:29: disturbances[0].probability: must be in [0, 1] (got 3)"});
}

TEST(DisturbanceLoaderTest, BundledSuiteLoads) {
  const std::filesystem::path dir = kSourceDir + "/scenarios/disturbances";
  std::vector<std::filesystem::path> files;
  for (const auto& item : std::filesystem::directory_iterator(dir)) {
    if (item.path().extension() == ".yaml") files.push_back(item.path());
  }
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 9u);
  std::vector<std::string> names;
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const LoadResult result = LoadScenario(file);
    ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
    const Scenario& s = *result.scenario;
    EXPECT_EQ(s.robot.backend, BackendType::kBullet);
    EXPECT_EQ(s.output.dir, std::filesystem::path(kSourceDir + "/runs/" + s.name));
    const ParameterErrors& p = s.parameter_errors;
    const bool any_error = p.wheel_radius || p.track || p.mass || p.inertia || p.d;
    EXPECT_TRUE(!s.disturbances.empty() || any_error);
    for (const DisturbanceSpec& spec : s.disturbances) EXPECT_FALSE(IsNoOp(spec));
    EXPECT_EQ(std::count(names.begin(), names.end(), s.name), 0);
    names.push_back(s.name);
  }
}

TEST(DisturbanceLoaderTest, TypeNamesArePhysicsOnlyAsDocumented) {
  struct Row {
    DisturbanceType type;
    const char* name;
    bool physics_only;
  };
  constexpr Row kRows[] = {
      {DisturbanceType::kForce, "force", true},
      {DisturbanceType::kTorque, "torque", true},
      {DisturbanceType::kFrictionPatch, "friction_patch", true},
      {DisturbanceType::kRamp, "ramp", true},
      {DisturbanceType::kBump, "bump", true},
      {DisturbanceType::kPayload, "payload", true},
      {DisturbanceType::kMotorTorqueScale, "motor_torque_scale", true},
      {DisturbanceType::kMotorFailure, "motor_failure", true},
      {DisturbanceType::kMotorDeadZone, "motor_dead_zone", true},
      {DisturbanceType::kBacklash, "backlash", true},
      {DisturbanceType::kCommandDelay, "command_delay", false},
      {DisturbanceType::kCommandDrop, "command_drop", false},
      {DisturbanceType::kVelocityInput, "velocity_input", false},
      {DisturbanceType::kEncoderNoise, "encoder_noise", false},
      {DisturbanceType::kEncoderSlip, "encoder_slip", false},
      {DisturbanceType::kOdometryNoise, "odometry_noise", false},
      {DisturbanceType::kGyroBias, "gyro_bias", false},
      {DisturbanceType::kGyroDrift, "gyro_drift", false},
  };
  for (const Row& row : kRows) {
    EXPECT_STREQ(DisturbanceTypeName(row.type), row.name);
    EXPECT_EQ(IsPhysicsOnly(row.type), row.physics_only) << row.name;
  }
}

// True when `entry` (on bullet) loads as a no-op
bool LoadsAsNoOp(std::string_view entry) {
  const LoadResult result = Load(WithEntry("bullet", entry));
  EXPECT_TRUE(result.errors.empty()) << entry << ": " << result.errors.front().Format();
  if (!result.errors.empty()) return false;
  return IsNoOp(result.scenario->disturbances.at(0));
}

TEST(DisturbanceLoaderTest, IsNoOpOnlyWithoutMagnitude) {
  // zero magnitude, as the values a key left out gives: no effect
  for (const std::string_view entry : {
           "{type: force, force_n: [0, 0, 0]}",
           "{type: force, profile: impulse, impulse_ns: [0, 0, 0]}",
           "{type: torque, profile: random, torque_nm: [0, 0, 0]}",
           "{type: motor_torque_scale, scale: 1}",
           "{type: motor_dead_zone, dead_zone_v: 0}",
           "{type: backlash, backlash_deg: 0}",
           "{type: command_delay, periods: 0}",
           "{type: command_drop, probability: 0}",
           "{type: velocity_input, frequency_hz: 1}",
           "{type: encoder_noise, std_ticks: 0}",
           "{type: encoder_slip, fraction: 0}",
           "{type: encoder_scale, scale_error: 0}",
           "{type: odometry_noise, std_fraction: 0}",
           "{type: gyro_bias, bias_radps: 0}",
           "{type: gyro_drift, drift_radps_per_s: 0}",
       }) {
    EXPECT_TRUE(LoadsAsNoOp(entry)) << entry;
  }
  // always an effect, whatever the values (a zero payload mass is refused by validation); any
  // magnitude: an effect
  for (const std::string_view entry : {
           "{type: friction_patch, polygon_m: [[0, 0], [1, 0], [0, 1]], friction: 0.9}",
           "{type: ramp, at_m: [1, 2], width_m: 1, height_m: 0.02, run_m: 0.5}",
           "{type: bump, at_m: [1, 2], length_m: 0.1, width_m: 1, height_m: 0.01}",
           "{type: payload, mass_kg: 1e-9}",
           "{type: motor_failure}",
           "{type: force, force_n: [0, 0, -1e-9]}",
           "{type: torque, torque_nm: [1, 0, 0]}",
           "{type: motor_torque_scale, scale: 0}",
           "{type: motor_dead_zone, dead_zone_v: 0.1}",
           "{type: backlash, backlash_deg: 0.5}",
           "{type: command_delay, periods: 1}",
           "{type: command_delay, periods: 0, jitter_s: 0.01}",
           "{type: command_drop, probability: 0.1}",
           "{type: velocity_input, v_bias_mps: -0.1}",
           "{type: velocity_input, w_bias_radps: 0.1}",
           "{type: velocity_input, v_amplitude_mps: 0.1, frequency_hz: 1}",
           "{type: velocity_input, w_amplitude_radps: 0.1, frequency_hz: 1}",
           "{type: encoder_noise, std_ticks: 1}",
           "{type: encoder_slip, fraction: 0.1}",
           "{type: encoder_scale, scale_error: -0.01}",
           "{type: odometry_noise, std_fraction: 0.01}",
           "{type: gyro_bias, bias_radps: -1e-6}",
           "{type: gyro_drift, drift_radps_per_s: 1e-9}",
       }) {
    EXPECT_FALSE(LoadsAsNoOp(entry)) << entry;
  }
}

TEST(DisturbanceLoaderTest, ZeroMagnitudeEntriesLoadAsNoOps) {
  // what a "zero disturbance" run writes must load, and be a no-op
  const LoadResult result =
      Load(WithTail("bullet",
                    "disturbances:\n"
                    "  - {type: force, profile: pulse, duration_s: 1, force_n: [0, 0, 0]}\n"
                    "  - {type: torque, profile: random, torque_nm: [0, 0, 0]}\n"
                    "  - {type: motor_torque_scale, scale: 1}\n"
                    "  - {type: motor_dead_zone, dead_zone_v: 0}\n"
                    "  - {type: backlash, backlash_deg: 0}\n"
                    "  - {type: command_delay, periods: 0, jitter_s: 0}\n"
                    "  - {type: command_drop, probability: 0}\n"
                    "  - {type: encoder_noise, std_ticks: 0}\n"
                    "  - {type: encoder_slip, fraction: 0}\n"
                    "  - {type: gyro_bias, bias_radps: 0}\n"
                    "  - {type: gyro_drift, drift_radps_per_s: 0}\n"));
  ASSERT_TRUE(result.errors.empty()) << result.errors.front().Format();
  ASSERT_EQ(result.scenario->disturbances.size(), 11u);
  for (const DisturbanceSpec& spec : result.scenario->disturbances) {
    EXPECT_TRUE(IsNoOp(spec)) << DisturbanceTypeName(spec.type);
  }
}

}  // namespace
}  // namespace twistbench
