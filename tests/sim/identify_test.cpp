// Identification against known parameters: the dynamic backend run with a th, identified from
// its log, must give that th back; and the fit on the other robots and its refusals.
#include "sim/identify/identify.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sim/loader/scenario_loader.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

const std::string kSteps = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/identify/steps.yaml";
const std::string kMultisine =
    std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/identify/multisine.yaml";

RunResult RunFile(const std::string& file, const std::vector<std::string>& overrides) {
  LoadResult loaded = LoadScenario(file, overrides);
  EXPECT_TRUE(loaded.errors.empty()) << (loaded.errors.empty() ? "" : loaded.errors[0].Format());
  RunResult r = RunScenario(*loaded.scenario);
  EXPECT_EQ(r.status, RunStatus::kOk) << r.reason;
  return r;
}

// the run's samples through its log.csv, as `twistbench identify` reads them
identify::Samples SamplesOf(const RunResult& r, const std::string& name) {
  const auto path = std::filesystem::path(::testing::TempDir()) / (name + "_log.csv");
  std::ofstream(path, std::ios::binary) << FormatLogCsv(r);
  std::string why;
  const auto s = identify::ReadSamples(path, why);
  EXPECT_TRUE(s.has_value()) << why;
  return s.value_or(identify::Samples{});
}

std::vector<std::string> WithTheta(std::vector<std::string> overrides,
                                   const std::array<double, 6>& th) {
  for (std::size_t i = 0; i < 6; ++i) {
    overrides.push_back(fmt::format("robot.dynamic.theta[{}]={}", i, th[i]));
  }
  return overrides;
}

struct Known {
  const char* name;
  std::array<double, 6> theta;
};

// the two published sets, and one with couplings ten times larger so that th3 and th5 matter.
// Tolerance: 1 % on th1, th2, th4, th6 and 0.01 on th3, th5 (the fit holds the coupling
// term at its mean over a period; the plant integrates it at 2 kHz).
class IdentifyKnownTest : public ::testing::TestWithParam<Known> {};

TEST_P(IdentifyKnownTest, RecoversTheThetaOfADynamicRun) {
  const Known& k = GetParam();
  for (const std::string& file : {kSteps, kMultisine}) {
    SCOPED_TRACE(file);
    const RunResult r =
        RunFile(file, WithTheta({"robot.backend=dynamic", "robot.firmware=ideal"}, k.theta));
    std::string why;
    const auto fit = identify::Identify(SamplesOf(r, k.name), {}, why);
    ASSERT_TRUE(fit.has_value()) << why;
    for (const std::size_t i : {0U, 1U, 3U, 5U}) {
      EXPECT_NEAR(fit->theta[i], k.theta[i], 0.01 * k.theta[i]) << "th" << i + 1;
    }
    for (const std::size_t i : {2U, 4U}) {
      EXPECT_TRUE(fit->identified[i]);
      EXPECT_NEAR(fit->theta[i], k.theta[i], 0.01) << "th" << i + 1;
    }
    EXPECT_NEAR(fit->tau_v_s, k.theta[0] / k.theta[3], 0.01 * k.theta[0] / k.theta[3]);
    EXPECT_LT(fit->nrmse_v_holdout, 0.01);
    EXPECT_LT(fit->nrmse_w_holdout, 0.01);
    EXPECT_GT(fit->holdout_rows, 100U);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sets, IdentifyKnownTest,
    ::testing::Values(Known{"pioneer3dx", {0.5338, 0.2168, -0.0134, 0.9560, -0.0843, 1.0590}},
                      Known{"pioneer3dx_laser", {0.2604, 0.2509, -0.0005, 0.9965, 0.0026, 1.0768}},
                      Known{"coupled", {0.5338, 0.2168, -0.134, 0.9560, -0.843, 1.0590}}),
    [](const ::testing::TestParamInfo<Known>& p) { return std::string(p.param.name); });

// the model's default set on `dynamic` (the caps in front, no ramps): the model file's th
TEST(IdentifyTest, TheDynamicDefaultIsTheModelFilesSet) {
  const RunResult r = RunFile(kSteps, {"robot.backend=dynamic"});
  std::string why;
  const auto fit = identify::Identify(SamplesOf(r, "default"), {}, why);
  ASSERT_TRUE(fit.has_value()) << why;
  EXPECT_NEAR(fit->tau_v_s, 0.5338 / 0.9560, 0.01);
  EXPECT_NEAR(fit->tau_w_s, 0.2168 / 1.0590, 0.01);
}

// the Bullet robot behind the firmware: a fit exists and its lag is the firmware's ramps',
// within 0.1 s of the kinematic robot behind the same firmware (a robot with no lag of its
// own); the steps of 0.1 .. 0.4 m/s ramp at 0.3 m/s^2 for 0.3 .. 1.3 s
TEST(IdentifyTest, TheBulletRobotsLagIsTheFirmwaresRamps) {
  std::string why;
  const auto bullet = identify::Identify(SamplesOf(RunFile(kSteps, {}), "bullet"), {}, why);
  ASSERT_TRUE(bullet.has_value()) << why;
  const auto ramps = identify::Identify(
      SamplesOf(RunFile(kSteps, {"robot.backend=kinematic"}), "kinematic"), {}, why);
  ASSERT_TRUE(ramps.has_value()) << why;
  EXPECT_GT(bullet->tau_v_s, 0.3);
  EXPECT_LT(bullet->tau_v_s, 0.8);
  EXPECT_NEAR(bullet->tau_v_s, ramps->tau_v_s, 0.1);
  EXPECT_NEAR(bullet->tau_w_s, ramps->tau_w_s, 0.1);
  EXPECT_NEAR(bullet->gain_v, 1.0, 0.05);
  EXPECT_NEAR(bullet->gain_w, 1.0, 0.05);
}

TEST(IdentifyTest, RefusesWhatItCannotFit) {
  std::string why;
  identify::Samples few{{0, 0.1, 0.2}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_FALSE(identify::Identify(few, {}, why).has_value());
  EXPECT_NE(why.find("3 rows"), std::string::npos) << why;
  // an ideal robot follows within a period: no lag
  const RunResult ideal = RunFile(kSteps, {"robot.backend=kinematic", "robot.firmware=ideal"});
  EXPECT_FALSE(identify::Identify(SamplesOf(ideal, "ideal"), {}, why).has_value());
  EXPECT_NE(why.find("no lag to fit"), std::string::npos) << why;
  // rows that are not evenly spaced
  identify::Samples s = SamplesOf(RunFile(kSteps, {"robot.backend=dynamic"}), "uneven");
  s.t_s[50] += 0.03;
  EXPECT_FALSE(identify::Identify(s, {}, why).has_value());
  EXPECT_NE(why.find("not evenly spaced"), std::string::npos) << why;
}

TEST(IdentifyTest, ReadSamplesNamesFileLineAndColumn) {
  const auto path = std::filesystem::path(::testing::TempDir()) / "bad_log.csv";
  std::ofstream(path) << "t_s,v_cmd_mps,w_cmd_radps,v_robot_mps,w_robot_radps\n0,0,0,0,0\n"
                         "0.1,0,zero,0,0\n";
  std::string why;
  EXPECT_FALSE(identify::ReadSamples(path, why).has_value());
  EXPECT_NE(why.find("bad_log.csv:3:7: w_cmd_radps: expected a number"), std::string::npos) << why;
  std::ofstream(path) << "t_s,v_cmd_mps\n0,0\n";
  EXPECT_FALSE(identify::ReadSamples(path, why).has_value());
  EXPECT_NE(why.find(":1:1: missing columns w_cmd_radps, v_robot_mps, w_robot_radps"),
            std::string::npos)
      << why;
}

}  // namespace
}  // namespace twistbench
