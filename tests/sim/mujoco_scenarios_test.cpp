// Every bundled scenario on the MuJoCo robot: it loads (nothing in it is refused on this engine)
// and runs to a status that is the engine's verdict on the controller (ok, lost, diverged), never
// a failure of the simulation. A scenario is a YAML file under scenarios/ with a top-level
// `duration_s` (studies, suites and tunes have none).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/loader/scenario_loader.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

std::vector<std::string> BundledScenarios() {
  std::vector<std::string> out;
  const std::filesystem::path root = std::filesystem::path(TWISTBENCH_SOURCE_DIR) / "scenarios";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string line;
    bool scenario = false;
    while (std::getline(in, line)) scenario |= line.rfind("duration_s:", 0) == 0;
    if (scenario) out.push_back(std::filesystem::relative(entry.path(), root).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class MujocoScenarioTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MujocoScenarioTest, RunsOnMujoco) {
  const std::string file = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/" + GetParam();
  const LoadResult loaded = LoadScenario(file, {"robot.backend=mujoco"});
  for (const ConfigError& e : loaded.errors) ADD_FAILURE() << e.Format();
  ASSERT_TRUE(loaded.scenario.has_value());
  const RunResult r = RunScenario(*loaded.scenario);
  EXPECT_NE(r.status, RunStatus::kFailed) << r.reason;
  EXPECT_GT(r.metrics.periods, 0);
}

INSTANTIATE_TEST_SUITE_P(Bundled, MujocoScenarioTest, ::testing::ValuesIn(BundledScenarios()),
                         [](const ::testing::TestParamInfo<std::string>& p) {
                           std::string name = p.param.substr(0, p.param.size() - 5);
                           std::replace_if(
                               name.begin(), name.end(), [](char c) { return !std::isalnum(c); },
                               '_');
                           return name;
                         });

// the scenarios are found: a rename that hid them all would pass the test above vacuously
TEST(MujocoScenarioTest, FindsTheBundledScenarios) {
  const std::vector<std::string> all = BundledScenarios();
  EXPECT_GE(all.size(), 20u);
  EXPECT_NE(std::find(all.begin(), all.end(), "paper_path_bullet.yaml"), all.end());
}

}  // namespace
}  // namespace twistbench
