// Loading a study: what is wrong with its values is reported once, at the study file's own
// line and column, before any run; a key, a sweep value, a controller or a base given twice is
// refused, naming the first.
#include "sim/study/study.hpp"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/study/compare.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;

// a small kinematic base whose lines the messages below point at
const char* kBase =
    "name: base\n"
    "duration_s: 20\n"
    "robot: {backend: kinematic, model: " TWISTBENCH_SOURCE_DIR
    "/models/pioneer3dx.yaml}\n"
    "reference: {type: velocity_profile, knots: [[0, 0.3, 0]]}\n"
    "controller:\n"
    "  type: stsmc\n"
    "  period_s: 0.1\n"
    "metrics: {transient_s: 5}\n";

class LoadStudyTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twistbench_load_study_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    base_ = dir_ / "base.yaml";
    std::ofstream(base_) << kBase;
    file_ = (dir_ / "study.yaml").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // the study's errors, formatted as the CLI prints them
  std::vector<std::string> Errors(const std::string& body) {
    std::ofstream(file_) << body;
    const StudyLoadResult r = LoadStudy(file_);
    EXPECT_EQ(r.study.has_value(), r.errors.empty());
    std::vector<std::string> messages;
    for (const ConfigError& e : r.errors) messages.push_back(e.Format());
    return messages;
  }

  fs::path dir_;
  fs::path base_;
  std::string file_;
};

using Messages = std::vector<std::string>;

// -1 is in 2 controllers x 3 values of d_m = 6 runs: one message, at the -1
TEST_F(LoadStudyTest, SweepValueOutOfRangeIsReportedOnceAtTheValue) {
  EXPECT_EQ(Errors("name: s\n"
                   "base: base.yaml\n"
                   "controllers: [stsmc, smc]\n"
                   "sweeps:\n"
                   "  - key: controller.period_s\n"
                   "    values: [0.1, -1]\n"
                   "  - key: controller.d_m\n"
                   "    values: [0.1, 0.2, 0.3]\n"),
            Messages{file_ + ":6:19: controller.period_s: must be > 0 (got -1)"});
}

TEST_F(LoadStudyTest, SweepOfAnUnknownKeyIsReportedOnceAtTheKey) {
  EXPECT_EQ(Errors("name: s\n"
                   "base: base.yaml\n"
                   "sweeps:\n"
                   "  - key: controller.perod_s\n"
                   "    values: [0.1, 0.2]\n"
                   "  - {key: \"controller.k[7]\", values: [1, 2]}\n"),
            (Messages{file_ + ":4:10: controller.perod_s: unknown key (did you mean \"period_s\"?)",
                      file_ + ":6:11: controller.k[7]: index out of range (got 7, the list has 4 "
                              "items)"}));
}

// the overrides item's value, inside its quotes, for every one of the 3 runs
TEST_F(LoadStudyTest, OverrideErrorIsReportedOnceAtItsValue) {
  EXPECT_EQ(Errors("name: s\n"
                   "base: base.yaml\n"
                   "overrides: [\"duration_s=-3\", controller.d_m=abc]\n"
                   "sweeps:\n"
                   "  - {key: controller.period_s, values: [0.1, 0.2, 0.3]}\n"),
            (Messages{file_ + ":3:25: duration_s: must be > 0 (got -3)",
                      file_ + ":3:45: controller.d_m: expected a number (got abc)"}));
}

// a drawn value out of range is reported at its parameter, with the first sample that drew one
TEST_F(LoadStudyTest, DrawnValueOutOfRangeIsReportedOnceAtItsParameter) {
  // the draws, as the study makes them (the base's own runs do not depend on the controller)
  StudySpec spec;
  spec.seed = 3;
  spec.bases = {base_};
  spec.samples = 10;
  spec.monte_carlo = {{"controller.d_m", Distribution::kNormal, 0.1, 0.3}};
  const std::vector<RunSpec> runs = EnumerateRuns(spec);
  ASSERT_EQ(runs.size(), 10u);
  int first_bad = -1, bad = 0;
  for (const RunSpec& r : runs) {
    if (std::stod(r.parameter_values[0]) <= 0.0) {
      if (first_bad < 0) first_bad = r.sample;
      ++bad;
    }
  }
  // some samples valid, more than one not: the message comes once, from the first
  ASSERT_GT(first_bad, 0);
  ASSERT_GT(bad, 1);
  EXPECT_EQ(Errors("name: s\n"
                   "base: base.yaml\n"
                   "seed: 3\n"
                   "monte_carlo:\n"
                   "  samples: 10\n"
                   "  parameters:\n"
                   "    - {key: controller.d_m, distribution: normal, mean: 0.1, std: 0.3}\n"),
            Messages{file_ + ":7:7: controller.d_m: must be > 0 (got " +
                     runs[static_cast<std::size_t>(first_bad)].parameter_values[0] +
                     ", drawn for sample " + std::to_string(first_bad) + ")"});
}

// the base's transient_s is fine alone and wrong with duration_s = 4, in the runs of both
// controllers: reported once where the base has it, naming the first run and its values
TEST_F(LoadStudyTest, ErrorInTheBaseNamesTheRunThatMeetsIt) {
  EXPECT_EQ(Errors("name: s\n"
                   "base: base.yaml\n"
                   "controllers: [stsmc, smc]\n"
                   "sweeps:\n"
                   "  - {key: duration_s, values: [20, 4]}\n"),
            Messages{base_.string() +
                     ":8:24: metrics.transient_s: must be below duration_s = 4 (got 5); in run 2 "
                     "of " +
                     file_ + ": duration_s=4, controller.type=stsmc"});
}

TEST_F(LoadStudyTest, KeysValuesControllersAndBasesGivenTwiceAreRefused) {
  EXPECT_EQ(
      Errors("name: dup\n"
             "bases: [base.yaml, ./base.yaml]\n"
             "controllers: [stsmc, smc, stsmc]\n"
             "overrides: [controller.d_m=0.2]\n"
             "sweeps:\n"
             "  - {key: \"controller.ke[0]\", values: [1, 2]}\n"
             "  - {key: \"controller.ke[00]\", values: [1, 1.0, 1e0]}\n"
             "  - {key: controller.d_m, values: [0.1, 0.3]}\n"
             "  - {key: controller.type, values: [fl]}\n"
             "monte_carlo:\n"
             "  samples: 2\n"
             "  parameters:\n"
             "    - {key: \"controller.ke[0]\", distribution: uniform, min: 1, max: 2}\n"
             "    - {key: seed, distribution: uniform, min: 1, max: 2}\n"),
      (Messages{
          file_ + ":2:20: bases[1]: duplicate of bases[0] at 2:9 (got ./base.yaml)",
          file_ + ":3:27: controllers[2]: duplicate of controllers[0] at 3:15 (got stsmc)",
          file_ + ":7:44: sweeps[1].values[1]: duplicate of sweeps[1].values[0] at 7:41 (got 1.0)",
          file_ + ":7:49: sweeps[1].values[2]: duplicate of sweeps[1].values[0] at 7:41 (got 1e0)",
          file_ +
              ":7:11: sweeps[1].key: duplicate of sweeps[0].key at 6:11 (got controller.ke[00])",
          file_ + ":8:11: sweeps[2].key: also set by overrides[0] at 4:13 (got controller.d_m)",
          file_ + ":9:11: sweeps[3].key: every run's controller comes from controllers at 3:14 "
                  "(got controller.type)",
          file_ + ":13:13: monte_carlo.parameters[0].key: also set by sweeps[0].key at 6:11 (got "
                  "controller.ke[0])",
          file_ + ":14:13: monte_carlo.parameters[1].key: every run's seed comes from the study's "
                  "seed (got seed)"}));
}

// values that differ, however close, and the same key in two places of one list are fine
TEST_F(LoadStudyTest, DistinctValuesAndKeysLoad) {
  EXPECT_EQ(Errors("name: s\n"
                   "base: base.yaml\n"
                   "sweeps:\n"
                   "  - {key: \"controller.ke[0]\", values: [1, 1.0001, \"1.5\"]}\n"
                   "  - {key: \"controller.ke[1]\", values: [0.5]}\n"),
            Messages{});
}

// 400 x 300 grid points are more runs than a study may have: refused where the count goes over,
// before any run is loaded; so are a million samples
TEST_F(LoadStudyTest, TooManyRunsAreRefusedAtTheListThatTakesTheCountOver) {
  std::string values_400, values_300;
  for (int i = 1; i <= 400; ++i) values_400 += (i > 1 ? ", " : "") + std::to_string(i);
  for (int i = 1; i <= 300; ++i) values_300 += (i > 1 ? ", " : "") + std::to_string(i);
  EXPECT_EQ(Errors("name: s\n"
                   "base: base.yaml\n"
                   "sweeps:\n"
                   "  - key: controller.ke[0]\n"
                   "    values: [" +
                   values_400 +
                   "]\n"
                   "  - key: controller.ke[1]\n"
                   "    values: [" +
                   values_300 + "]\n"),
            Messages{file_ + ":7:13: sweeps[1].values: base x sweeps[0].values x sweeps[1].values "
                             "= 1 x 400 x 300 = 120000 runs or more, more than the 100000 a study "
                             "may have"});
  EXPECT_EQ(
      Errors("name: s\n"
             "base: base.yaml\n"
             "controllers: [stsmc]\n"
             "monte_carlo:\n"
             "  samples: 1000000\n"
             "  parameters: [{key: controller.d_m, distribution: uniform, min: 0.1, max: 0.2}]\n"),
      Messages{file_ + ":5:12: monte_carlo.samples: base x controllers x monte_carlo.samples "
                       "= 1 x 1 x 1e+06 = 1e+06 runs or more, more than the 100000 a study "
                       "may have"});
}

// compare suites: a controller twice is refused; an override's problem is reported once at the
// override, not once per scenario and controller
TEST_F(LoadStudyTest, CompareSuiteReportsOverridesOnceAndRefusesControllersTwice) {
  const fs::path other = dir_ / "other.yaml";
  fs::copy_file(base_, other);
  const std::string suite = (dir_ / "suite.yaml").string();
  std::ofstream(suite) << "name: t\n"
                          "scenarios: [base.yaml, other.yaml, ./base.yaml]\n"
                          "controllers: [stsmc, smc, stsmc]\n"
                          "overrides: [controller.period_s=0]\n"
                          "checks: [stsmc.rms_Lh_e_m <= 1]\n";
  CompareLoadResult r = LoadCompareSuite(suite);
  std::vector<std::string> messages;
  for (const ConfigError& e : r.errors) messages.push_back(e.Format());
  EXPECT_EQ(messages,
            (Messages{suite + ":2:36: scenarios[2]: duplicate of scenarios[0] at 2:13 (got "
                              "./base.yaml)",
                      suite + ":3:27: controllers[2]: duplicate of controllers[0] at 3:15 (got "
                              "stsmc)"}));
  std::ofstream(suite) << "name: t\n"
                          "scenarios: [base.yaml, other.yaml]\n"
                          "controllers: [stsmc, smc]\n"
                          "overrides: [controller.period_s=0]\n"
                          "checks: [stsmc.rms_Lh_e_m <= 1]\n";
  messages.clear();
  for (const ConfigError& e : LoadCompareSuite(suite).errors) messages.push_back(e.Format());
  EXPECT_EQ(messages, Messages{suite + ":4:33: controller.period_s: must be > 0 (got 0)"});
}

}  // namespace
}  // namespace twistbench
