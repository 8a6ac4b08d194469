// Control laws written in Python (`controller.type: python`): given what a built-in law is
// given, the Python STSMC reproduces the built-in one's log to the bit; a law that returns the
// command gets it sent; every way a law can fail ends its run as failed with the traceback's
// last line; a bad `controller.python` is refused with file:line:col.
#include "sim/laws/python_law.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;
using testing::kSourceDir;

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the paper's scenario with its controller block replaced by `controller` (a YAML block at two
// spaces' indent, starting with its type), loaded as a file of `folder`
Scenario PaperPath(const std::string& controller, const fs::path& folder,
                   const std::vector<std::string>& overrides = {}) {
  std::string yaml = ReadFile(kSourceDir + "/scenarios/paper_path.yaml");
  const std::string old = "controller:\n  type: stsmc\n";
  const std::size_t at = yaml.find(old);
  EXPECT_NE(at, std::string::npos);
  yaml.replace(at, old.size(), "controller:\n" + controller);
  const std::string model = "model: ../models/pioneer3dx.yaml";
  yaml.replace(yaml.find(model), model.size(), "model: " + kSourceDir + "/models/pioneer3dx.yaml");
  LoadResult r = LoadScenarioFromString(yaml, (folder / "scenario.yaml").string(), overrides);
  for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
  return r.scenario.value();
}

const char* kPythonStsmc =
    "  type: python\n"
    "  python:\n"
    "    module: stsmc.py\n"
    "    class: Stsmc\n"
    "    params: {k: [0.05, 0.1, 0.004, 0.005]}\n";

// every number of two runs' rows, compared exactly
void ExpectSameRows(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    const LogRow& x = a.rows[k];
    const LogRow& y = b.rows[k];
    SCOPED_TRACE("row " + std::to_string(k));
    ASSERT_EQ(x.true_pose.x_m, y.true_pose.x_m);
    ASSERT_EQ(x.true_pose.y_m, y.true_pose.y_m);
    ASSERT_EQ(x.true_pose.theta_rad, y.true_pose.theta_rad);
    for (int i = 0; i < 2; ++i) {
      ASSERT_EQ(x.control.s[i], y.control.s[i]);
      ASSERT_EQ(x.control.sigma[i], y.control.sigma[i]);
      ASSERT_EQ(x.control.u1[i], y.control.u1[i]);
    }
    ASSERT_EQ(x.control.command.v_mps, y.control.command.v_mps);
    ASSERT_EQ(x.control.command.w_radps, y.control.command.w_radps);
    ASSERT_EQ(x.control.saturated, y.control.saturated);
  }
}

class PythonLawTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twistbench_python_law_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(kSourceDir + "/scenarios/laws/stsmc.py", dir_ / "stsmc.py");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // a law file in the test's folder
  void Law(const std::string& name, const std::string& source) {
    std::ofstream(dir_ / name) << source;
  }

  fs::path dir_;
};

// the same law in Python and in C++: the same log, on the kinematic robot and on Bullet, with
// the limits acting often enough that the advance is held back (anti-windup) in some periods
TEST_F(PythonLawTest, PythonStsmcGivesTheBuiltInLawsLogToTheBit) {
  for (const std::string backend : {"kinematic", "bullet"}) {
    SCOPED_TRACE(backend);
    const std::vector<std::string> overrides = {"robot.backend=" + backend, "duration_s=40",
                                                "controller.limits.v_max_mps=0.45"};
    const Scenario builtin = PaperPath("  type: stsmc\n", dir_, overrides);
    const Scenario python = PaperPath(kPythonStsmc, dir_, overrides);
    const RunResult a = RunScenario(builtin);
    const RunResult b = RunScenario(python);
    ASSERT_EQ(a.status, RunStatus::kOk) << a.reason;
    ASSERT_EQ(b.status, RunStatus::kOk) << b.reason;
    ExpectSameRows(a, b);
    const auto limited = std::count_if(a.rows.begin(), a.rows.end(),
                                       [](const LogRow& r) { return r.control.saturated; });
    EXPECT_GT(limited, 10);
    EXPECT_LT(limited, static_cast<long>(a.rows.size()) - 10);
    // and the sigma the law keeps is not all zero: the state crosses the process too
    EXPECT_NE(b.rows.back().control.sigma[0], 0.0);
  }
}

// a law of its own returns (v, w): sent as it is, eq. (11) bypassed, u1 logged as 0
TEST_F(PythonLawTest, ACommandLawSetsTheCommandItself) {
  Law("feedforward.py",
      "class Feedforward:\n"
      "    output = 'command'\n"
      "    def __init__(self, gain=1.0):\n"
      "        self.gain = gain\n"
      "    def update(self, x):\n"
      "        return (self.gain * x.reference.v, x.reference.w)\n");
  const Scenario sc = PaperPath(
      "  type: python\n  python: {module: feedforward.py, class: Feedforward, params: {gain: "
      "0.5}}\n",
      dir_, {"duration_s=2", "metrics.transient_s=0"});
  const RunResult r = RunScenario(sc);
  ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_EQ(r.rows.size(), 21u);
  for (const LogRow& row : r.rows) {
    EXPECT_EQ(row.control.command_unsaturated.v_mps, 0.5 * row.reference.v_mps);
    EXPECT_EQ(row.control.command_unsaturated.w_radps, row.reference.w_radps);
    EXPECT_EQ(row.control.u1[0], 0.0);
  }
}

struct Failure {
  const char* name;
  const char* update;      // the body of update(self, x), at 8 spaces
  const char* reason;      // what the run's reason starts with
  const char* extra = "";  // more of controller.python
};

class PythonLawFailureTest : public PythonLawTest, public ::testing::WithParamInterface<Failure> {};

TEST_P(PythonLawFailureTest, EndsTheRunAsFailedWithTheTracebacksLastLine) {
  const Failure& f = GetParam();
  Law("law.py", std::string("import math, os, time\n"
                            "class Law:\n"
                            "    def __init__(self):\n"
                            "        pass\n"
                            "    def update(self, x):\n"
                            "        if x.t < 1.0:\n"
                            "            return (0.0, 0.0)\n") +
                    f.update + "\n");
  const Scenario sc = PaperPath(
      std::string("  type: python\n  python: {module: law.py, class: Law") + f.extra + "}\n", dir_,
      {"duration_s=5", "metrics.transient_s=0"});
  const RunResult r = RunScenario(sc);
  EXPECT_EQ(r.status, RunStatus::kFailed);
  EXPECT_EQ(r.reason.rfind(f.reason, 0), 0u) << r.reason;
  // the periods before the failure are kept
  EXPECT_EQ(r.rows.size(), 10u);
}

INSTANTIATE_TEST_SUITE_P(
    Ways, PythonLawFailureTest,
    ::testing::Values(
        Failure{"raises", "        raise RuntimeError('boom')",
                "controller.python: RuntimeError: boom (law.py:8 in update) (at t = 1 s)"},
        Failure{"nan", "        return (math.nan, 0.0)",
                "controller.python: ValueError: Law.update's result must be finite (got (nan, "
                "0.0)) (at t = 1 s)"},
        Failure{"shape", "        return 1.5",
                "controller.python: ValueError: Law.update's result must be two numbers (got "
                "1.5)"},
        Failure{"three", "        return [1, 2, 3]",
                "controller.python: ValueError: Law.update's result must be two numbers (got [1, "
                "2, 3])"},
        Failure{"exits", "        os._exit(3)",
                "controller.python: the Python process (python3) exited with status 3 (at t = 1 "
                "s)"},
        Failure{"hangs", "        time.sleep(30)",
                "controller.python: no answer to update at t = 1 s within timeout_s = 0.5 s "
                "(killed)",
                ", timeout_s: 0.5"}),
    [](const ::testing::TestParamInfo<Failure>& p) { return std::string(p.param.name); });

// a law that cannot be made fails its run before the first period
TEST_F(PythonLawTest, ALawThatCannotBeMadeFailsItsRun) {
  Law("law.py", "class Law:\n    def __init__(self, gain):\n        pass\n");
  Law("broken.py", "class Law(:\n");
  struct Case {
    std::string python;
    std::string reason;
  };
  for (const Case& c : std::vector<Case>{
           {"{module: law.py, class: Missing}",
            "controller.python: AttributeError: law.py has no class Missing"},
           {"{module: law.py, class: Law, params: {gain: 1, nope: 2}}",
            "controller.python: TypeError: Law.__init__() got an unexpected keyword argument "
            "'nope'"},
           {"{module: law.py, class: Law, params: {gain: 1}}",
            "controller.python: TypeError: Law has no update(period) method"},
           {"{module: broken.py, class: Law}", "controller.python: SyntaxError: "},
           {"{module: law.py, class: Law, interpreter: ./no/python}",
            "controller.python.interpreter: cannot run " + (dir_ / "no/python").string() +
                ": No such file or directory"}}) {
    SCOPED_TRACE(c.python);
    const RunResult r =
        RunScenario(PaperPath("  type: python\n  python: " + c.python + "\n", dir_));
    EXPECT_EQ(r.status, RunStatus::kFailed);
    EXPECT_EQ(r.reason.rfind(c.reason, 0), 0u) << r.reason;
    EXPECT_TRUE(r.rows.empty());
  }
}

// the loader refuses what cannot be a Python law, with file:line:col and the key
TEST(PythonLawLoaderTest, BadLawsAreRefusedWithFileLineColumn) {
  using testing::At;
  using testing::kInlineFile;
  const auto messages = testing::ControllerMessages;
  EXPECT_EQ(messages("  type: python\n"),
            std::vector<std::string>{At(6, 9,
                                        "controller.type: type python needs the law's "
                                        "controller.python: {module, class} (got no "
                                        "controller.python)")});
  EXPECT_EQ(messages("  type: python\n  python: {module: nowhere.py, class: Law}\n"),
            std::vector<std::string>{At(7, 20,
                                        "controller.python.module: no such file: " +
                                            (fs::path(testing::kData) / "nowhere.py").string() +
                                            " (got nowhere.py)")});
  EXPECT_EQ(messages("  type: python\n  python: {module: ../../scenarios/laws/pi_s.py, class: "
                     "1Law, params: {a-b: 1}}\n"),
            (std::vector<std::string>{
                At(7, 57, "controller.python.class: expected a Python class name (got 1Law)"),
                At(7, 72,
                   "controller.python.params.a-b: a keyword argument must be a Python "
                   "name (got a-b)")}));
  EXPECT_EQ(messages("  type: python\n  python: {module: ../../scenarios/laws/pi_s.py, class: "
                     "PiS, timeout_s: 1e7}\n"),
            std::vector<std::string>{
                At(7, 73, "controller.python.timeout_s: must be at most 1e+06 s (got 1e7)")});
  EXPECT_EQ(messages("  type: python\n  python: {modul: x.py, class: Law}\n"),
            (std::vector<std::string>{
                At(7, 11, "controller.python.module: missing required key"),
                At(7, 12, "controller.python.modul: unknown key (did you mean \"module\"?)")}));
}

}  // namespace
}  // namespace twistbench
