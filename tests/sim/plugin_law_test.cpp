// Control laws built out of tree (`controller.type: plugin`): the bundled PI plugin gives the
// Python PI law's log to the bit, so a plugin is given what a Python law (and a built-in one)
// is; a plugin of its own kind sends its command; every way a plugin can fail ends its run as
// failed with its message; a library that is not a plugin of this ABI is refused at load with
// file:line:col.
#include "sim/laws/plugin_law.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;
using testing::kSourceDir;

const std::string kPlugins = TWISTBENCH_TEST_PLUGINS;

// the bundled Python PI law's scenario, with `sets`
Scenario PiScenario(std::vector<std::string> sets) {
  LoadResult r = LoadScenario(kSourceDir + "/scenarios/paper_path_python.yaml", sets);
  for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
  return r.scenario.value();
}

// the scenario run with the plugin `library` and its params
std::vector<std::string> Plugin(const std::string& library, std::vector<std::string> more = {}) {
  more.insert(more.begin(), {"controller.type=plugin", "controller.plugin.library=" + library});
  return more;
}

TEST(PluginLawTest, PluginPiGivesThePythonPiLogToTheBit) {
  for (const std::string backend : {"kinematic", "dynamic"}) {
    SCOPED_TRACE(backend);
    const std::vector<std::string> common = {"robot.backend=" + backend, "duration_s=40",
                                             "controller.limits.v_max_mps=0.45",
                                             "controller.python.params.kp=0.2"};
    std::vector<std::string> plugin = Plugin("pi_s_plugin", {"controller.plugin.params.kp=0.2"});
    plugin.insert(plugin.end(), common.begin(), common.end());
    const RunResult python = RunScenario(PiScenario(common));
    const RunResult native = RunScenario(PiScenario(plugin));
    ASSERT_EQ(python.status, RunStatus::kOk) << python.reason;
    ASSERT_EQ(native.status, RunStatus::kOk) << native.reason;
    EXPECT_EQ(FormatLogCsv(native), FormatLogCsv(python));
    // the limits acted in some periods (the advance held back) and the state moved
    const auto limited = std::count_if(python.rows.begin(), python.rows.end(),
                                       [](const LogRow& r) { return r.control.saturated; });
    EXPECT_GT(limited, 10);
    EXPECT_NE(native.rows.back().control.sigma[0], 0.0);
  }
}

// the plugin's table says it gives the command: sent as it is, u1 logged as 0
TEST(PluginLawTest, ACommandPluginSetsTheCommandItself) {
  const RunResult r = RunScenario(
      PiScenario(Plugin(kPlugins + "/faulty_law.so", {"controller.plugin.params.mode=none",
                                                      "duration_s=2", "metrics.transient_s=0"})));
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_EQ(r.rows.size(), 21u);
  for (const LogRow& row : r.rows) {
    EXPECT_EQ(row.control.command_unsaturated.v_mps, row.reference.v_mps);
    EXPECT_EQ(row.control.command_unsaturated.w_radps, row.reference.w_radps);
    EXPECT_EQ(row.control.u1[0], 0.0);
  }
}

TEST(PluginLawTest, FailuresEndTheRunAsFailedWithThePluginsMessage) {
  struct Case {
    std::string mode;
    std::string reason;
    std::size_t rows;
  };
  for (const Case& c : std::vector<Case>{
           {"throw", "controller.plugin: faulty: boom (at t = 1 s)", 10},
           {"nan",
            "controller.plugin: faulty returned a value that is not finite (nan, 0; sigma 0, 0) "
            "(at t = 1 s)",
            10},
           {"create", "controller.plugin: faulty cannot be made: cannot make it", 0}}) {
    SCOPED_TRACE(c.mode);
    const RunResult r = RunScenario(
        PiScenario(Plugin(kPlugins + "/faulty_law.so", {"controller.plugin.params.mode=" + c.mode,
                                                        "duration_s=5", "metrics.transient_s=0"})));
    EXPECT_EQ(r.status, RunStatus::kFailed);
    EXPECT_EQ(r.reason, c.reason);
    EXPECT_EQ(r.rows.size(), c.rows);
  }
}

// a plugin of another ABI, a library that is no plugin, a file that is no library, a name
// nowhere on the search path: refused at load, at the key
TEST(PluginLawTest, WhatIsNoPluginOfThisAbiIsRefusedAtLoad) {
  using testing::At;
  const auto messages = testing::ControllerMessages;
  // the message, up to what was written (which it shortens)
  auto starts = [&](const std::string& controller, const std::string& prefix) {
    const std::vector<std::string> got = messages(controller);
    ASSERT_EQ(got.size(), 1u) << ::testing::PrintToString(got);
    EXPECT_EQ(got[0].rfind(At(7, 21, prefix), 0), 0u) << got[0];
  };
  const std::string old_abi = kPlugins + "/old_abi_law.so";
  starts("  type: plugin\n  plugin: {library: " + old_abi + "}\n",
         "controller.plugin.library: " + old_abi +
             ": built for the law ABI 99; this twistbench loads ABI 1 (rebuild it against this "
             "twistbench's headers) (got ");
  const std::string not_a_law = kPlugins + "/not_a_law.so";
  starts("  type: plugin\n  plugin: {library: " + not_a_law + "}\n",
         "controller.plugin.library: " + not_a_law +
             ": not a twistbench law plugin (it exports no twistbench_law_abi_version and "
             "twistbench_law_table: TWISTBENCH_LAW_PLUGIN writes them) (got ");
  const std::vector<std::string> no_library =
      messages("  type: plugin\n  plugin: {library: ./inline.yaml}\n");
  ASSERT_EQ(no_library.size(), 1u);
  EXPECT_EQ(no_library[0].rfind(At(7, 21,
                                   "controller.plugin.library: " + testing::kData +
                                       "/inline.yaml: cannot load it: "),
                                0),
            0u)
      << no_library[0];
  const std::vector<std::string> nowhere = messages("  type: plugin\n  plugin: {library: nope}\n");
  ASSERT_EQ(nowhere.size(), 1u);
  EXPECT_EQ(nowhere[0].rfind(At(7, 21, "controller.plugin.library: no plugin nope.so in "), 0), 0u)
      << nowhere[0];
  EXPECT_EQ(messages("  type: plugin\n"),
            std::vector<std::string>{At(6, 9,
                                        "controller.type: type plugin needs the law's "
                                        "controller.plugin: {library} (got no "
                                        "controller.plugin)")});
}

// a name without a / is found on $TWISTBENCH_PLUGIN_PATH before twistbench's own folder
TEST(PluginLawTest, ANameIsFoundOnThePluginPath) {
  ASSERT_TRUE(FindLawPlugin("pi_s_plugin").has_value());
  EXPECT_FALSE(FindLawPlugin("faulty_law").has_value());
  ASSERT_EQ(setenv("TWISTBENCH_PLUGIN_PATH", ("/nonexistent:" + kPlugins).c_str(), 1), 0);
  const auto found = FindLawPlugin("faulty_law");
  unsetenv("TWISTBENCH_PLUGIN_PATH");
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, fs::path(kPlugins) / "faulty_law.so");
}

}  // namespace
}  // namespace twistbench
