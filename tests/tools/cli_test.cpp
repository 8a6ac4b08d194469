// The `twistbench` CLI as a user runs it: exit codes, messages and files.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace fs = std::filesystem;

namespace {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CliResult RunCli(const std::string& args) {
  CliResult r;
  const std::string cmd = std::string(TWISTBENCH_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kPaper = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/paper_path.yaml";

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("twistbench_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CliTest, VersionAndHelp) {
  const CliResult v = RunCli("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("twistbench 0."), std::string::npos) << v.output;
  const CliResult h = RunCli("run --help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.output.find("--set"), std::string::npos) << h.output;
}

TEST_F(CliTest, UnknownOptionIsBadInput) {
  EXPECT_EQ(RunCli("run " + kPaper + " --no-such-flag").exit_code, 2);
  EXPECT_EQ(RunCli("frobnicate").exit_code, 2);
}

TEST_F(CliTest, PaperScenarioRunsAndWritesOutputs) {
  const fs::path out = dir_ / "paper";
  const CliResult r = RunCli("run " + kPaper + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("status ok"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("RMS"), std::string::npos) << r.output;
  const std::string log = ReadFile(out / "log.csv");
  EXPECT_EQ(log.rfind("t_s,x_m,y_m,theta_rad,xd_m,yd_m,thetad_rad,vd_mps,wd_radps,", 0), 0u);
  for (const char* col : {"Lh_e_m", "phi_e_rad", "s1", "s2", "v_cmd_mps", "w_cmd_radps",
                          "wR_cmd_radps", "wL_cmd_radps", "saturated"}) {
    EXPECT_NE(log.substr(0, log.find('\n')).find(col), std::string::npos) << col;
  }
  const std::string metrics = ReadFile(out / "metrics.json");
  EXPECT_NE(metrics.find("\"status\": \"ok\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"controller\": \"stsmc\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "scenario.yaml"));
  // no temporary files left behind
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
}

TEST_F(CliTest, TwoRunsGiveByteIdenticalLogs) {
  ASSERT_EQ(RunCli("run -q " + kPaper + " --out " + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(RunCli("run -q " + kPaper + " --out " + (dir_ / "b").string()).exit_code, 0);
  const std::string a = ReadFile(dir_ / "a" / "log.csv");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, ReadFile(dir_ / "b" / "log.csv"));
  EXPECT_EQ(ReadFile(dir_ / "a" / "metrics.json"), ReadFile(dir_ / "b" / "metrics.json"));
}

TEST_F(CliTest, SetOverridesAScalar) {
  const CliResult r = RunCli("run -q " + kPaper + " --out " + (dir_ / "smc").string() +
                             " --set controller.type=smc --set duration_s=5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string metrics = ReadFile(dir_ / "smc" / "metrics.json");
  EXPECT_NE(metrics.find("\"controller\": \"smc\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("\"periods\": 51"), std::string::npos) << metrics;
}

TEST_F(CliTest, BadInputExitsTwoAndCreatesNoOutput) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "name: bad\n"
                        "duration_s: 10\n"
                        "robot: {backend: kinematic, model: " TWISTBENCH_SOURCE_DIR
                        "/models/pioneer3dx.yaml}\n"
                        "reference: {type: velocity_profile, knots: [[0, 0.3, 0]]}\n"
                        "controller:\n"
                        "  type: stsmc\n"
                        "  period_s: -0.1\n";
  const fs::path out = dir_ / "out";
  const CliResult r = RunCli("run " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bad.string() + ":7:13: controller.period_s: "), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  // a bad --set value is reported against the override, with the same validation
  const CliResult s = RunCli("run " + kPaper + " --out " + out.string() +
                             " --set controller.d_m=0");
  EXPECT_EQ(s.exit_code, 2) << s.output;
  EXPECT_NE(s.output.find("--set:1:"), std::string::npos) << s.output;
  EXPECT_NE(s.output.find("controller.d_m"), std::string::npos) << s.output;
  EXPECT_FALSE(fs::exists(out));
  // a missing file
  EXPECT_EQ(RunCli("run " + (dir_ / "nope.yaml").string()).exit_code, 2);
}

TEST_F(CliTest, DivergingRunExitsOneAndKeepsItsLog) {
  const fs::path out = dir_ / "div";
  // the reference runs at 2 m/s, the robot is capped at 0.1 m/s: Lh_e grows past 1 m
  const CliResult r = RunCli("run " + kPaper + " --out " + out.string() +
                             " --set divergence_Lh_e_m=1 --set controller.limits.v_max_mps=0.1"
                             " --set reference.v_max_mps=2 --set reference.a_max_mps2=2");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("status diverged"), std::string::npos) << r.output;
  EXPECT_NE(ReadFile(out / "metrics.json").find("\"status\": \"diverged\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "log.csv"));
}

}  // namespace
