// The `twistbench` CLI as a user runs it: exit codes, messages and files.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "render/image.hpp"
#include "tests/arcos/loopback_client.hpp"

namespace fs = std::filesystem;
namespace tbr = twistbench::render;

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
           ("twistbench_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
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
  // the paper's figures, reported in the summary
  EXPECT_NE(r.output.find("plots: "), std::string::npos) << r.output;
  for (const char* plot : {"trajectory.png", "error_Lh.png", "error_phi.png", "velocity_v.png",
                           "velocity_w.png", "sliding_s.png", "sliding_sigma.png"}) {
    ASSERT_TRUE(fs::exists(out / "plots" / plot)) << plot << "\n" << r.output;
    EXPECT_GT(fs::file_size(out / "plots" / plot), 1000u) << plot;
  }
  // no temporary files left behind
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
}

TEST_F(CliTest, TwoRunsGiveByteIdenticalLogs) {
  ASSERT_EQ(RunCli("run -q --no-plots " + kPaper + " --out " + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(RunCli("run -q --no-plots " + kPaper + " --out " + (dir_ / "b").string()).exit_code, 0);
  const std::string a = ReadFile(dir_ / "a" / "log.csv");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, ReadFile(dir_ / "b" / "log.csv"));
  EXPECT_EQ(ReadFile(dir_ / "a" / "metrics.json"), ReadFile(dir_ / "b" / "metrics.json"));
}

TEST_F(CliTest, SetOverridesAScalar) {
  const CliResult r =
      RunCli("run -q --no-plots " + kPaper + " --out " + (dir_ / "smc").string() +
             " --set controller.type=smc --set duration_s=5 --set metrics.transient_s=0");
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
  const CliResult s =
      RunCli("run " + kPaper + " --out " + out.string() + " --set controller.d_m=0");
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
  const CliResult r = RunCli("run --no-plots " + kPaper + " --out " + out.string() +
                             " --set divergence_Lh_e_m=1 --set controller.limits.v_max_mps=0.1"
                             " --set reference.v_max_mps=2 --set reference.a_max_mps2=2");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("status diverged"), std::string::npos) << r.output;
  EXPECT_NE(ReadFile(out / "metrics.json").find("\"status\": \"diverged\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "log.csv"));
}

TEST_F(CliTest, LostRunExitsOneAndSaysSo) {
  const fs::path out = dir_ / "lost";
  // capped at 0.1 m/s behind a 0.5 m/s reference: more than 3 Lh_d behind for 5 s
  const CliResult r = RunCli("run --no-plots " + kPaper + " --out " + out.string() +
                             " --set controller.limits.v_max_mps=0.1");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("status lost (|Lh_e| stayed above limits.lost_Lh_d_ratio x Lh_d = "
                          "0.9 m for 5 s"),
            std::string::npos)
      << r.output;
  EXPECT_NE(ReadFile(out / "metrics.json").find("\"status\": \"lost\""), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "log.csv"));
}

// 15 short Bullet runs: long enough for a second process to meet the first one's lock
const fs::path kCliStudy = fs::path(TWISTBENCH_SOURCE_DIR) / "tests" / "data" / "cli_study.yaml";

// `twistbench batch STUDY -j 1 -q --out OUT` as a child, once its journal holds `lines` lines
// (the header is one); its pid, or -1
pid_t StartBatch(const fs::path& study, const fs::path& out, int lines) {
  const pid_t child = fork();
  if (child == 0) {
    execl(TWISTBENCH_CLI, TWISTBENCH_CLI, "batch", study.c_str(), "-j", "1", "-q", "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path journal = out / "journal.csv";
  for (int k = 0; k < 3000; ++k) {
    if (fs::exists(journal)) {
      const std::string j = ReadFile(journal);
      if (std::count(j.begin(), j.end(), '\n') >= lines) break;
    }
    usleep(2000);
  }
  return child;
}

// Ctrl-C on `twistbench batch`: the CLI turns the signal into the library's cancellation, the
// runs in progress finish and are kept, the exit code is 130, and --resume finishes the study
TEST_F(CliTest, InterruptedBatchExits130AndResumes) {
  const fs::path study = kCliStudy;
  const fs::path out = dir_ / "study";
  const pid_t child = StartBatch(study, out, 2);
  ASSERT_GT(child, 0);
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(out / "results.csv"));
  const CliResult resumed =
      RunCli("batch " + study.string() + " -j 2 -q --resume --out " + out.string());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  const std::string results = ReadFile(out / "results.csv");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 16);  // header + 15 runs
}

// Ctrl-C as a terminal sends it, to the whole process group, on a study of a Python law: the
// laws' processes are in groups of their own, so they do not see it; the runs in progress
// finish ok (no KeyboardInterrupt in the journal) and --resume finishes the study
TEST_F(CliTest, CtrlCOnAStudyOfAPythonLawIsTheStudysToHandle) {
  const fs::path study =
      fs::path(TWISTBENCH_SOURCE_DIR) / "scenarios" / "studies" / "python_law.yaml";
  const fs::path out = dir_ / "study";
  const pid_t child = fork();
  if (child == 0) {
    setpgid(0, 0);  // a terminal's foreground group of its own
    execl(TWISTBENCH_CLI, TWISTBENCH_CLI, "batch", study.c_str(), "-j", "2", "-q", "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(child, 0);
  const fs::path journal = out / "journal.csv";
  for (int k = 0; k < 5000; ++k) {
    if (fs::exists(journal)) {
      const std::string j = ReadFile(journal);
      if (std::count(j.begin(), j.end(), '\n') >= 4) break;  // some runs done, a Python one too
    }
    usleep(2000);
  }
  kill(-child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string kept = ReadFile(journal);
  EXPECT_EQ(kept.find("KeyboardInterrupt"), std::string::npos) << kept;
  EXPECT_EQ(kept.find(",failed,"), std::string::npos) << kept;
  const CliResult resumed =
      RunCli("batch " + study.string() + " -j 2 -q --resume --out " + out.string());
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  const std::string results = ReadFile(out / "results.csv");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 25);  // header + 24 runs
  EXPECT_EQ(results.find(",failed,"), std::string::npos) << results;
}

// two batches on one folder: the second is refused (exit 2), naming the first one's pid, and
// the first finishes untouched; --out '' is refused, not replaced by the default
TEST_F(CliTest, ASecondBatchOnTheSameFolderIsRefused) {
  const fs::path study = kCliStudy;
  const fs::path out = dir_ / "study";
  const pid_t child = StartBatch(study, out, 1);
  ASSERT_GT(child, 0);
  const CliResult second = RunCli("batch " + study.string() + " -j 1 -q --out " + out.string());
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(
      second.output.find("is in use by another batch or tune (pid " + std::to_string(child) + ")"),
      std::string::npos)
      << second.output;
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string results = ReadFile(out / "results.csv");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 16);  // header + 15 runs, once each
  const CliResult empty = RunCli("run " + kPaper + " --out ''");
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_NE(empty.output.find("must not be empty"), std::string::npos) << empty.output;
  EXPECT_EQ(RunCli("batch " + study.string() + " --shard 1/2x").exit_code, 2);
  const CliResult workers = RunCli("batch " + study.string() + " -j -1");
  EXPECT_EQ(workers.exit_code, 2) << workers.output;
  EXPECT_NE(workers.output.find("--jobs: must be 0 (every core) or more, got -1"),
            std::string::npos)
      << workers.output;
  EXPECT_EQ(RunCli("batch " + study.string() + " --shard 0/99999999999").exit_code, 2);
  EXPECT_EQ(RunCli("serve " + kPaper + " --speed nan").exit_code, 2);
}

// run, batch and tune folders each say what they are (.twistbench-kind): each command refuses
// a folder of another kind, or one holding what it does not write, before writing anything
// there, and --resume still takes a folder of its own kind
TEST_F(CliTest, EachCommandTakesOnlyAFolderOfItsOwnKind) {
  const fs::path data = fs::path(TWISTBENCH_SOURCE_DIR) / "tests" / "data" / "tune";
  const std::string tune = "tune " + (data / "initial_pose.yaml").string() + " -j 2 -q --out ";
  const std::string batch = "batch " + (data / "line_study.yaml").string() + " -j 2 -q --out ";
  const fs::path run = dir_ / "run", study = dir_ / "study", tuned = dir_ / "tuned";
  ASSERT_EQ(
      RunCli("run -q --no-plots " + (data / "line_ideal.yaml").string() + " --out " + run.string())
          .exit_code,
      0);
  ASSERT_EQ(RunCli(batch + study.string()).exit_code, 0);
  ASSERT_EQ(RunCli(tune + tuned.string()).exit_code, 0);
  EXPECT_EQ(ReadFile(run / ".twistbench-kind"), "run\n");
  EXPECT_EQ(ReadFile(study / ".twistbench-kind"), "batch\n");
  EXPECT_EQ(ReadFile(tuned / ".twistbench-kind"), "tune\n");
  const std::string study_fingerprint = ReadFile(study / "fingerprint.txt");
  const std::string tune_fingerprint = ReadFile(tuned / "fingerprint.txt");

  const auto refused = [&](const std::string& command, const std::string& why) {
    const CliResult r = RunCli(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << command << "\n" << r.output;
  };
  refused(batch + tuned.string(), tuned.string() + " holds a tune's outputs (" +
                                      (tuned / ".twistbench-kind").string() +
                                      " says so), not a batch's: choose another --out");
  refused(batch + run.string(), "holds a run's outputs");
  refused(tune + study.string(), "holds a batch's outputs");
  refused(tune + run.string(), "holds a run's outputs");
  refused("run -q " + kPaper + " --out " + study.string(), "which no earlier output there would");
  // a folder of someone else's: neither takes it
  const fs::path mine = dir_ / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "keep";
  refused(batch + mine.string(),
          "holds notes.txt, which no batch writes: refusing to take the folder");
  refused(tune + mine.string(), "holds notes.txt, which no tune writes");
  EXPECT_EQ(ReadFile(mine / "notes.txt"), "keep");
  EXPECT_FALSE(fs::exists(mine / "fingerprint.txt"));
  EXPECT_FALSE(fs::exists(mine / ".twistbench-kind"));
  // nothing of the folders refused changed
  EXPECT_EQ(ReadFile(study / "fingerprint.txt"), study_fingerprint);
  EXPECT_EQ(ReadFile(tuned / "fingerprint.txt"), tune_fingerprint);
  EXPECT_TRUE(fs::exists(run / "log.csv"));
  // each kind resumes its own, and removes what a killed writer left half-written there (pid
  // 999999999 is above any Linux pid_max)
  const fs::path stale = study / ".summary.json.999999999.4.tmp";
  std::ofstream(stale) << "{";
  EXPECT_EQ(RunCli(batch + study.string() + " --resume").exit_code, 0);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(RunCli(tune + tuned.string() + " --resume").exit_code, 0);
}

// `twistbench tune` killed with SIGKILL in the middle: --resume replays history.csv (a line cut
// by the kill is dropped) and ends with the history and best.yaml of a tune never interrupted,
// byte for byte; a malformed objective is exit 2 at its file:line:col
TEST_F(CliTest, TuneKilledWithSigkillResumesToTheUninterruptedResult) {
  const fs::path tune =
      fs::path(TWISTBENCH_SOURCE_DIR) / "tests" / "data" / "tune" / "initial_pose_slow.yaml";
  const fs::path whole = dir_ / "whole", killed = dir_ / "killed";
  const CliResult first = RunCli("tune " + tune.string() + " -j 2 -q --out " + whole.string());
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("--set robot.initial_pose.x_m="), std::string::npos) << first.output;

  const pid_t child = fork();
  if (child == 0) {
    execl(TWISTBENCH_CLI, TWISTBENCH_CLI, "tune", tune.c_str(), "-j", "2", "-q", "--out",
          killed.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path history = killed / "history.csv";
  for (int k = 0; k < 5000; ++k) {  // up to 10 s for 12 evaluations (header included)
    if (fs::exists(history)) {
      const std::string h = ReadFile(history);
      if (std::count(h.begin(), h.end(), '\n') >= 12) break;
    }
    usleep(2000);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(killed / "best.yaml")) << "the tune finished before the kill";
  const std::string cut = ReadFile(history);
  EXPECT_GE(std::count(cut.begin(), cut.end(), '\n'), 12);
  EXPECT_LT(cut.size(), ReadFile(whole / "history.csv").size());

  EXPECT_EQ(RunCli("tune " + tune.string() + " -q --out " + killed.string()).exit_code, 2);
  const CliResult resumed =
      RunCli("tune " + tune.string() + " -j 1 -q --resume --out " + killed.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(ReadFile(killed / "history.csv"), ReadFile(whole / "history.csv"));
  EXPECT_EQ(ReadFile(killed / "best.yaml"), ReadFile(whole / "best.yaml"));

  const fs::path bad = dir_ / "bad_tune.yaml";
  std::ofstream(bad) << "name: bad\nstudy: " << (tune.parent_path() / "line_study.yaml").string()
                     << "\nparameters: [{key: robot.initial_pose.x_m, min: -1, max: 0}]\n"
                        "objective: mean(rms_Lh_e_m) +* 2\n";
  const CliResult refused = RunCli("tune " + bad.string() + " --out " + (dir_ / "bad").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find(bad.string() +
                                ":4:30: objective: expected a number, an aggregate such as "
                                "mean(rms_Lh_e_m), or ( (got '*')"),
            std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// --- snapshots, `twistbench render`, plots ---

// an output path that is not a regular file is refused, never replaced: `render --out` once
// renamed its PNG over /dev/full (here a FIFO and a folder stand in for a device)
TEST_F(CliTest, RenderRefusesToReplaceWhatIsNotAFile) {
  const fs::path run = dir_ / "run";
  ASSERT_EQ(RunCli("run -q --no-plots " + kPaper +
                   " --set duration_s=2 --set metrics.transient_s=0 --out " + run.string())
                .exit_code,
            0);
  const fs::path fifo = dir_ / "fifo.png";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const CliResult r =
      RunCli("render " + run.string() + " --at 1 --size 16 16 --out " + fifo.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("exists and is not a regular file: refusing to replace it"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::is_fifo(fifo));
  fs::create_directories(dir_ / "folder.png");
  EXPECT_EQ(RunCli("render " + run.string() + " --at 1 --size 16 16 --out " +
                   (dir_ / "folder.png").string())
                .exit_code,
            1);
  EXPECT_TRUE(fs::is_directory(dir_ / "folder.png"));
  // a regular file is replaced as before
  std::ofstream(dir_ / "old.png") << "old";
  EXPECT_EQ(
      RunCli("render " + run.string() + " --at 1 --size 16 16 --out " + (dir_ / "old.png").string())
          .exit_code,
      0);
  EXPECT_GT(fs::file_size(dir_ / "old.png"), 3u);
}

const std::string kPush = std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/disturbances/push.yaml";
// the push (100 N along +y at t = 30 s on the Bullet robot), snapshots at 0 and 30 s, 320x240
const std::string kPushWithSnapshots =
    kPush +
    " --set duration_s=31 --set snapshots.every_s=30 --set snapshots.camera=chase"
    " --set snapshots.size_px[0]=320 --set snapshots.size_px[1]=240";

// a copy of `src` with `from` replaced by `to` (once), written to `dst`
void WriteEdited(const fs::path& src, const fs::path& dst, const std::string& from,
                 const std::string& to) {
  std::string text = ReadFile(src);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  std::ofstream(dst, std::ios::binary) << text;
}

// the share of pixels that differ from the top-left one (a blank image has none)
double NonUniformShare(const tbr::Image& image) {
  const auto first = image.At(0, 0);
  int differing = 0;
  for (int y = 0; y < image.height_px; ++y) {
    for (int x = 0; x < image.width_px; ++x) differing += image.At(x, y) != first ? 1 : 0;
  }
  return static_cast<double>(differing) / (image.width_px * image.height_px);
}

TEST_F(CliTest, SnapshotsArePngsOfTheRequestedSizeNamedWithTimeAndCamera) {
  const fs::path out = dir_ / "push";
  const CliResult r = RunCli("run --no-plots " + kPushWithSnapshots + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("snapshots: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(2 images, camera chase, 320x240)"), std::string::npos) << r.output;
  for (const char* name : {"t000.0s_chase.png", "t030.0s_chase.png"}) {
    const tbr::PngReadResult png = tbr::ReadPng(out / "snapshots" / name);
    ASSERT_TRUE(png.ok()) << name << ": " << png.error;
    EXPECT_EQ(png.image.width_px, 320);
    EXPECT_EQ(png.image.height_px, 240);
    // ground, grid, paths and the robot: far from one colour
    EXPECT_GT(NonUniformShare(png.image), 0.5) << name;
  }
  // nothing else in the folder (no temporary files)
  EXPECT_EQ(std::distance(fs::directory_iterator(out / "snapshots"), fs::directory_iterator()), 2);
}

TEST_F(CliTest, SnapshotsNeverChangeTheLog) {
  const std::string run =
      "run -q --no-plots " + kPaper + " --set duration_s=10 --set metrics.transient_s=0";
  ASSERT_EQ(RunCli(run + " --out " + (dir_ / "none").string()).exit_code, 0);
  const CliResult r = RunCli(run + " --out " + (dir_ / "shots").string() +
                             " --set snapshots.every_s=2 --set snapshots.size_px[0]=160"
                             " --set snapshots.size_px[1]=120");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(
      std::distance(fs::directory_iterator(dir_ / "shots" / "snapshots"), fs::directory_iterator()),
      6);  // 0, 2, ..., 10 s
  const std::string log = ReadFile(dir_ / "none" / "log.csv");
  EXPECT_GT(log.size(), 10000u);
  EXPECT_EQ(log, ReadFile(dir_ / "shots" / "log.csv"));
  EXPECT_EQ(ReadFile(dir_ / "none" / "metrics.json"), ReadFile(dir_ / "shots" / "metrics.json"));
}

// a run into an earlier run's folder replaces it as a set: the earlier run's snapshots go with
// it; a folder that is not a run's is refused before anything runs, and kept as it was
TEST_F(CliTest, ARunReplacesAnEarlierRunsFolderWholeAndNothingElse) {
  const std::string run =
      "run -q --no-plots " + kPaper + " --set duration_s=4 --set metrics.transient_s=0";
  const fs::path out = dir_ / "run";
  ASSERT_EQ(RunCli(run +
                   " --set snapshots.every_s=2 --set snapshots.size_px[0]=32"
                   " --set snapshots.size_px[1]=24 --out " +
                   out.string())
                .exit_code,
            0);
  ASSERT_TRUE(fs::exists(out / "snapshots" / "t002.0s_top.png"));
  ASSERT_EQ(RunCli(run + " --set controller.type=smc --out " + out.string()).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "snapshots"));  // not the earlier run's images beside this log
  EXPECT_NE(ReadFile(out / "scenario.yaml").find("smc"), std::string::npos);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"run"});  // no temporary folder left beside it

  const fs::path mine = dir_ / "mine";
  fs::create_directories(mine);
  std::ofstream(mine / "notes.txt") << "keep";
  const CliResult r = RunCli(run + " --out " + mine.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;  // refused before the run (after it: a write error, 1)
  EXPECT_NE(r.output.find("--out: " + mine.string() + " holds notes.txt"), std::string::npos)
      << r.output;
  EXPECT_EQ(ReadFile(mine / "notes.txt"), "keep");
  EXPECT_FALSE(fs::exists(mine / "log.csv"));

  // a place nothing can be written in is refused before the run too, not after it (/proc takes
  // no new files, even from root)
  if (fs::is_directory("/proc")) {
    const CliResult p = RunCli(run + " --out /proc/twistbench_run");
    EXPECT_EQ(p.exit_code, 2) << p.output;
    EXPECT_NE(p.output.find("twistbench: --out: cannot create /proc/twistbench_run: cannot make a "
                            "file in /proc: "),
              std::string::npos)
        << p.output;
    EXPECT_EQ(p.output.find("log.csv"), std::string::npos) << p.output;
  }
}

// a run's outputs are a set: when one cannot be written (here the report, past a file-size
// limit of 400 blocks, 200 KiB in sh's 512-byte blocks or 400 KiB in bash's, that log.csv fits
// in) the run exits 1 and the earlier run's folder stays as
// it was; a run killed by that limit (SIGXFSZ) leaves its staged folder, which the next run
// into the same folder removes
TEST_F(CliTest, ARunThatCannotWriteItsOutputsLeavesTheEarlierFolderAsItWas) {
  const fs::path out = dir_ / "run";
  const std::string run = "run -q " + kPaper +
                          " --set duration_s=20 --set metrics.transient_s=0"
                          " --set snapshots.every_s=4 --out " +
                          out.string();
  ASSERT_EQ(RunCli(run).exit_code, 0);
  ASSERT_TRUE(fs::exists(out / "report.html"));
  const std::string log = ReadFile(out / "log.csv");
  const std::string report = ReadFile(out / "report.html");
  ASSERT_GT(report.size(), 450u * 1024u);  // the limit below stops it
  ASSERT_LT(log.size(), 150u * 1024u);     // and not log.csv
  const auto limited = [&](const std::string& shell) {
    CliResult r;
    const std::string cmd = shell + " exec " + std::string(TWISTBENCH_CLI) + " " + run +
                            " --set controller.type=smc 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    return r;
  };
  const auto staged = [&] {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(".run.new-", 0) == 0) names.push_back(name);
    }
    return names;
  };
  const CliResult full = limited("trap '' XFSZ; ulimit -f 400;");
  EXPECT_EQ(full.exit_code, 1) << full.output;
  EXPECT_NE(
      full.output.find("File too large; nothing was written, " + out.string() + " is as it was"),
      std::string::npos)
      << full.output;
  EXPECT_EQ(ReadFile(out / "log.csv"), log);
  EXPECT_EQ(ReadFile(out / "report.html"), report);
  EXPECT_TRUE(staged().empty());

  const CliResult killed = limited("ulimit -f 400;");
  EXPECT_EQ(killed.exit_code, -SIGXFSZ) << killed.output;
  EXPECT_EQ(ReadFile(out / "log.csv"), log);
  EXPECT_EQ(staged().size(), 1u);
  ASSERT_EQ(RunCli(run).exit_code, 0);
  EXPECT_TRUE(staged().empty());  // the killed run's staged folder is gone
}

TEST_F(CliTest, RenderReproducesTheInRunSnapshotPixelForPixel) {
  const fs::path out = dir_ / "push";
  ASSERT_EQ(RunCli("run -q --no-plots " + kPushWithSnapshots + " --out " + out.string()).exit_code,
            0);
  // the push acts at 30 s: its arrow is in both images
  for (const char* at : {"30", "0"}) {
    const fs::path again = dir_ / ("again_" + std::string(at) + ".png");
    const CliResult r = RunCli("render " + out.string() + " --at " + at +
                               " --camera chase --size 320 240 --out " + again.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const tbr::PngReadResult a = tbr::ReadPng(
        out / "snapshots" / (std::string(at) == "30" ? "t030.0s_chase.png" : "t000.0s_chase.png"));
    const tbr::PngReadResult b = tbr::ReadPng(again);
    ASSERT_TRUE(a.ok() && b.ok()) << a.error << b.error;
    EXPECT_EQ(a.image.width_px, b.image.width_px);
    EXPECT_EQ(a.image.height_px, b.image.height_px);
    EXPECT_TRUE(a.image.rgba == b.image.rgba) << "t = " << at << " s differs";
  }
  // without options: the scenario's camera and size, into RUN_DIR/snapshots/
  fs::remove(out / "snapshots" / "t030.0s_chase.png");
  const CliResult d = RunCli("render " + out.string() + " --at 30");
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const tbr::PngReadResult c = tbr::ReadPng(out / "snapshots" / "t030.0s_chase.png");
  ASSERT_TRUE(c.ok()) << c.error;
  EXPECT_EQ(c.image.width_px, 320);
  // a top view of a run that took no snapshots, at the default size
  const CliResult top = RunCli("render " + out.string() + " --at 12.34 --camera top --out " +
                               (dir_ / "top.png").string());
  ASSERT_EQ(top.exit_code, 0) << top.output;
  EXPECT_NE(top.output.find("(t = 12.3 s, camera top, 320x240)"), std::string::npos) << top.output;
}

TEST_F(CliTest, RenderRejectsBadInputWithExitTwo) {
  const CliResult none = RunCli("render " + (dir_ / "nope").string() + " --at 1");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(
      none.output.find("twistbench render: " + (dir_ / "nope").string() + ": no such run folder"),
      std::string::npos)
      << none.output;
  const fs::path out = dir_ / "short";
  ASSERT_EQ(RunCli("run -q --no-plots " + kPaper +
                   " --set duration_s=2 --set metrics.transient_s=0 --out " + out.string())
                .exit_code,
            0);
  const CliResult late = RunCli("render " + out.string() + " --at 2.2");
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_NE(late.output.find("twistbench render: --at 2.2 is outside the log (0 .. 2 s)"),
            std::string::npos)
      << late.output;
  EXPECT_EQ(RunCli("render " + out.string() + " --at 1 --camera side").exit_code, 2);
  EXPECT_EQ(RunCli("render " + out.string() + " --at 1 --size 8 8").exit_code, 2);
  EXPECT_EQ(RunCli("render " + out.string()).exit_code, 2);  // --at is required
  fs::remove(out / "log.csv");
  const CliResult nolog = RunCli("render " + out.string() + " --at 1");
  EXPECT_EQ(nolog.exit_code, 2);
  EXPECT_NE(nolog.output.find((out / "log.csv").string() + ": no such file (not a finished run?)"),
            std::string::npos)
      << nolog.output;
}

TEST_F(CliTest, RunWithoutAMeshSaysWhyAndSucceeds) {
  // a model folder without pioneer3dx.obj
  fs::create_directories(dir_ / "models");
  fs::copy_file(fs::path(TWISTBENCH_SOURCE_DIR) / "models" / "pioneer3dx.yaml",
                dir_ / "models" / "pioneer3dx.yaml");
  const fs::path scenario = dir_ / "scenario.yaml";
  WriteEdited(kPaper, scenario, "../models/pioneer3dx.yaml",
              (dir_ / "models" / "pioneer3dx.yaml").string());
  const CliResult r =
      RunCli("run -q --no-plots " + scenario.string() +
             " --set duration_s=1 --set metrics.transient_s=0 --set snapshots.every_s=1 --out " +
             (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no snapshots: render: mesh " +
                          (dir_ / "models" / "pioneer3dx.obj").string() + ": no such file"),
            std::string::npos)
      << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "log.csv"));
}

TEST_F(CliTest, RunWithoutMatplotlibSaysWhyAndSucceeds) {
  // a Python that has no matplotlib, as plot_run.py reports it (exit 3)
  const fs::path python = dir_ / "python3";
  std::ofstream(python) << "#!/bin/sh\n"
                           "echo 'plot_run.py: no plots: matplotlib is not available to "
                           "/usr/bin/python3 (No module named matplotlib)' >&2\n"
                           "exit 3\n";
  fs::permissions(python, fs::perms::owner_all);
  setenv("TWISTBENCH_PLOT_PYTHON", python.c_str(), 1);
  const CliResult r =
      RunCli("run -q " + kPaper + " --set duration_s=1 --set metrics.transient_s=0 --out " +
             (dir_ / "out").string());
  unsetenv("TWISTBENCH_PLOT_PYTHON");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("no plots: matplotlib is not available to /usr/bin/python3 (No "
                          "module named matplotlib)\n"),
            std::string::npos)
      << r.output;
  // no interpreter at all
  setenv("TWISTBENCH_PLOT_PYTHON", (dir_ / "no_python").c_str(), 1);
  const CliResult n =
      RunCli("run -q " + kPaper + " --set duration_s=1 --set metrics.transient_s=0 --out " +
             (dir_ / "out2").string());
  unsetenv("TWISTBENCH_PLOT_PYTHON");
  EXPECT_EQ(n.exit_code, 0) << n.output;
  EXPECT_NE(n.output.find("no plots: cannot run " + (dir_ / "no_python").string() +
                          ": No such file or directory"),
            std::string::npos)
      << n.output;
}

// --- `twistbench serve` hardened: a handshake timeout, an idle timeout, a cap on the
// record, and an unusable --out found before serving. Real serve processes on free loopback
// ports, driven by a raw socket speaking ARCOS bytes worked by hand; every wait is bounded.

using Bytes = std::vector<unsigned char>;
using SteadyClock = std::chrono::steady_clock;

double SecondsSince(SteadyClock::time_point t0) {
  return std::chrono::duration<double>(SteadyClock::now() - t0).count();
}

// an ARCOS packet with a one-byte payload c: the checksum is 00 c (docs/arcos.md: SYNC0 is
// FA FB 03 00 00 00). SYNC0 and PULSE are command 0, SYNC1 and OPEN 1, SYNC2 and CLOSE 2.
Bytes OneByteCommand(unsigned char c) { return {0xFA, 0xFB, 0x03, c, 0x00, c}; }
const Bytes kPulsePacket = OneByteCommand(0);
const Bytes kOpenPacket = OneByteCommand(1);
const Bytes kClosePacket = OneByteCommand(2);

using twistbench::arcos::testing::LoopbackClient;

// SYNC0, SYNC1, SYNC2 sent by hand, each reply awaited, then OPEN and the first SIP (type 0x32
// or 0x33)
bool OpenSession(LoopbackClient& c) {
  for (const int sync : {0, 1, 2}) {
    c.Send(OneByteCommand(static_cast<unsigned char>(sync)));
    const std::optional<Bytes> reply = c.Next(2.0);
    if (!reply || reply->empty() || (*reply)[0] != sync) return false;
  }
  c.Send(kOpenPacket);
  for (int i = 0; i < 20; ++i) {
    const std::optional<Bytes> p = c.Next(0.1);
    if (p && !p->empty() && ((*p)[0] == 0x32 || (*p)[0] == 0x33)) return true;
  }
  return false;
}

// waits up to timeout_s for the server to close the connection, dropping what it sends
bool ClosedWithin(LoopbackClient& c, double timeout_s) {
  const auto t0 = SteadyClock::now();
  while (!c.closed() && SecondsSince(t0) < timeout_s) c.Next(0.05);
  return c.closed();
}

// `twistbench serve ARGS` as a child, stdout and stderr into `output`; its port from the
// "listening on 127.0.0.1:PORT" line (0 if none within 10 s)
class ServeChild {
 public:
  ServeChild(const std::vector<std::string>& args, const fs::path& output) : output_(output) {
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      std::vector<char*> argv = {const_cast<char*>(TWISTBENCH_CLI), const_cast<char*>("serve")};
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(TWISTBENCH_CLI, argv.data());
      _exit(127);
    }
    const std::string marker = "listening on 127.0.0.1:";
    const auto t0 = SteadyClock::now();
    while (pid_ > 0 && SecondsSince(t0) < 10.0) {
      const std::string text = ReadFile(output_);
      if (const std::size_t at = text.find(marker); at != std::string::npos) {
        port_ = std::atoi(text.c_str() + at + marker.size());
        break;
      }
      usleep(10000);
    }
  }
  ~ServeChild() { Wait(0.0); }
  ServeChild(const ServeChild&) = delete;
  ServeChild& operator=(const ServeChild&) = delete;

  int port() const { return port_; }
  std::string output() const { return ReadFile(output_); }
  // its exit code within timeout_s; -2 when it had to be killed (SIGKILL to its pid)
  int Wait(double timeout_s) {
    const auto t0 = SteadyClock::now();
    int status = 0;
    while (pid_ > 0) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      if (SecondsSince(t0) >= timeout_s) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        pid_ = -1;
        return -2;
      }
      usleep(10000);
    }
    return -2;
  }

 private:
  fs::path output_;
  pid_t pid_ = -1;
  int port_ = 0;
};

// `twistbench ARGS` killed after timeout_s (then exit code 137): a serve that wrongly starts
// serving cannot hang the test
CliResult RunCliWithin(int timeout_s, const std::string& args) {
  CliResult r;
  const std::string cmd = "timeout -s KILL " + std::to_string(timeout_s) + " " +
                          std::string(TWISTBENCH_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::size_t LineCount(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// --out is checked before serving: a path under a file, an existing file, a folder that is
// not a run's (it would be replaced as a whole, as by `run --out`), a folder nothing can be
// written in; each exits 2 naming --out, and nothing is served or touched. Bad timeout and cap
// values are usage errors.
TEST_F(CliTest, ServeRefusesAnUnusableOutBeforeServing) {
  std::ofstream(dir_ / "file") << "x";
  fs::create_directories(dir_ / "notes");
  std::ofstream(dir_ / "notes" / "notes.txt") << "mine";
  std::vector<std::pair<fs::path, std::string>> cases = {
      {dir_ / "file",
       (dir_ / "file").string() + " exists and is not a folder: refusing to replace it"},
      {dir_ / "file" / "out", "cannot create " + (dir_ / "file" / "out").string() + ": " +
                                  (dir_ / "file").string() + " is not a folder"},
      {dir_ / "notes",
       (dir_ / "notes").string() +
           " holds notes.txt, which no earlier output there would: refusing to replace the "
           "folder; choose another"},
  };
  // /proc takes no new files, even from root (who may write in any folder of mode 0500)
  if (fs::is_directory("/proc")) {
    cases.push_back({"/proc/twistbench_out",
                     "cannot create /proc/twistbench_out: cannot make a file in /proc: "});
  }
  for (const auto& [out, why] : cases) {
    const CliResult r = RunCliWithin(10, "serve " + kPaper + " --port 0 --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << out << "\n" << r.output;
    EXPECT_NE(r.output.find("twistbench serve: --out: " + why), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("; nothing was served\n"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("listening on"), std::string::npos) << r.output;
  }
  EXPECT_EQ(ReadFile(dir_ / "file"), "x");
  EXPECT_EQ(ReadFile(dir_ / "notes" / "notes.txt"), "mine");
  for (const char* bad :
       {"--handshake-timeout-s 0", "--handshake-timeout-s nan", "--idle-timeout-s -1",
        "--idle-timeout-s inf", "--max-rows 0", "--max-rows 1000001"}) {
    const CliResult r = RunCliWithin(
        10, "serve " + kPaper + " --port 0 " + bad + " --out " + (dir_ / "ok").string());
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.output;
    EXPECT_EQ(r.output.find("listening on"), std::string::npos) << r.output;
  }
}

// a connection that never sends the handshake holds the one client slot (another client is
// turned away) only until --handshake-timeout-s; then the real client is served and recorded
TEST_F(CliTest, ServeClosesAConnectionThatNeverHandshakesAndServesTheRealClient) {
  const fs::path out = dir_ / "served";
  ServeChild serve({kPaper, "--port", "0", "--speed", "4", "--handshake-timeout-s", "0.3", "--set",
                    "duration_s=1", "--set", "metrics.transient_s=0", "--out", out.string()},
                   dir_ / "serve.txt");
  ASSERT_GT(serve.port(), 0) << serve.output();
  const auto t0 = SteadyClock::now();
  LoopbackClient stuck(serve.port());
  ASSERT_TRUE(stuck.connected());
  {
    LoopbackClient early(serve.port());
    EXPECT_TRUE(ClosedWithin(early, 2.0));
  }
  // never before the timeout (it runs from the accept, after our connect); the upper bound is
  // the timeout plus scheduling on a loaded machine
  ASSERT_TRUE(ClosedWithin(stuck, 3.0)) << serve.output();
  const double held_s = SecondsSince(t0);
  EXPECT_GE(held_s, 0.3);
  EXPECT_LT(held_s, 3.0);
  LoopbackClient real(serve.port());
  ASSERT_TRUE(OpenSession(real)) << serve.output();
  // PULSE every 50 ms past the record's 1 s of simulated time (0.25 s of wall clock), then CLOSE
  const auto t1 = SteadyClock::now();
  while (SecondsSince(t1) < 0.5) {
    real.Send(kPulsePacket);
    real.Next(0.05);
  }
  real.Send(kClosePacket);
  EXPECT_EQ(serve.Wait(10.0), 0) << serve.output();
  const std::string text = serve.output();
  EXPECT_NE(text.find("refused a second client from 127.0.0.1:"), std::string::npos) << text;
  EXPECT_NE(text.find(" did not complete the handshake within 0.3 s; robot stopped\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("2 session(s), 1 refused, 1 handshake and 0 idle timeouts;"),
            std::string::npos)
      << text;
  EXPECT_EQ(LineCount(ReadFile(out / "log.csv")), 1u + 11u);  // header, 0 .. 1 s every 0.1 s
  EXPECT_NE(ReadFile(out / "metrics.json").find("\"status\": \"ok\""), std::string::npos);
}

// a client that pulses is served past --idle-timeout-s; once it sends nothing, not even PULSE,
// it is closed after the timeout as a disconnect is; the record runs on to duration_s (6 s of
// simulated time, 1.5 s of wall clock) and is written
TEST_F(CliTest, ServeDropsASilentClientAndWritesTheRecord) {
  const fs::path out = dir_ / "new" / "folders" / "served";  // made at the end, not before
  ServeChild serve({kPaper, "--port", "0", "--speed", "4", "--idle-timeout-s", "0.3", "--set",
                    "duration_s=6", "--set", "metrics.transient_s=0", "--out", out.string()},
                   dir_ / "serve.txt");
  ASSERT_GT(serve.port(), 0) << serve.output();
  LoopbackClient c(serve.port());
  ASSERT_TRUE(OpenSession(c)) << serve.output();
  // PULSE every 50 ms for 0.6 s, twice the timeout: still served
  const auto t1 = SteadyClock::now();
  while (SecondsSince(t1) < 0.6) {
    c.Send(kPulsePacket);
    c.Next(0.05);
  }
  EXPECT_FALSE(c.closed());
  const auto t0 = SteadyClock::now();  // before the last packet
  c.Send(kPulsePacket);
  ASSERT_TRUE(ClosedWithin(c, 3.0)) << serve.output();
  const double silent_s = SecondsSince(t0);
  EXPECT_GE(silent_s, 0.3);
  EXPECT_LT(silent_s, 3.0);
  EXPECT_EQ(serve.Wait(10.0), 0) << serve.output();
  const std::string text = serve.output();
  EXPECT_NE(text.find(" sent nothing for 0.3 s; robot stopped\n"), std::string::npos) << text;
  EXPECT_NE(text.find("1 session(s), 0 refused, 0 handshake and 1 idle timeouts;"),
            std::string::npos)
      << text;
  EXPECT_EQ(LineCount(ReadFile(out / "log.csv")), 1u + 61u);  // header, 0 .. 6 s every 0.1 s
  EXPECT_NE(ReadFile(out / "metrics.json").find("\"status\": \"ok\""), std::string::npos);
}

// the record stops at --max-rows: the serve ends at once with one line saying so, closes the
// client and writes the rows it has (60 s of simulated time would take 15 s of wall clock)
TEST_F(CliTest, ServeEndsAtMaxRowsAndWritesWhatItRecorded) {
  const fs::path out = dir_ / "served";
  ServeChild serve({kPaper, "--port", "0", "--speed", "4", "--max-rows", "5", "--set",
                    "duration_s=60", "--set", "metrics.transient_s=0", "--out", out.string()},
                   dir_ / "serve.txt");
  ASSERT_GT(serve.port(), 0) << serve.output();
  LoopbackClient c(serve.port());
  ASSERT_TRUE(OpenSession(c)) << serve.output();
  const auto t0 = SteadyClock::now();
  while (!c.closed() && SecondsSince(t0) < 5.0) {
    c.Send(kPulsePacket);
    c.Next(0.05);
  }
  EXPECT_TRUE(c.closed());
  EXPECT_EQ(serve.Wait(5.0), 0) << serve.output();
  const std::string text = serve.output();
  const std::string line =
      "twistbench serve: the record reached --max-rows = 5 at t = 0.4 s of duration_s = 60 s; "
      "serve ended, writing what was recorded\n";
  EXPECT_NE(text.find(line), std::string::npos) << text;
  EXPECT_EQ(text.find(line), text.rfind(line)) << text;      // once
  EXPECT_EQ(LineCount(ReadFile(out / "log.csv")), 1u + 5u);  // header, 0 .. 0.4 s
  EXPECT_NE(ReadFile(out / "metrics.json")
                .find("\"reason\": \"the record reached --max-rows = 5 at t = 0.4 s of "
                      "duration_s = 60 s\""),
            std::string::npos);
}

// compare --junit and --markdown: a path no file can be written to is refused with exit 2
// before anything runs (no --out folder appears), naming the option; so are two options naming
// one file, and the compare.md of --out
TEST_F(CliTest, CompareRefusesUnusableReportFilesBeforeRunning) {
  const std::string suite = std::string(TWISTBENCH_SOURCE_DIR) + "/tests/data/compare/pass.yaml";
  const fs::path out = dir_ / "out";
  std::ofstream(dir_ / "file") << "x";
  const std::string base = "compare " + suite + " --out " + out.string() + " ";
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"--junit ''", "--junit: must not be empty"},
      {"--markdown ''", "--markdown: must not be empty"},
      {"--junit " + dir_.string(),
       "twistbench compare: --junit: " + dir_.string() +
           " exists and is not a regular file: refusing to replace it; nothing was run\n"},
      {"--markdown " + (dir_ / "file" / "t.md").string(),
       "twistbench compare: --markdown: cannot write " + (dir_ / "file" / "t.md").string() + ": " +
           (dir_ / "file").string() + " is not a folder; nothing was run\n"},
      {"--junit " + (dir_ / "r").string() + "/",
       "twistbench compare: --junit: " + (dir_ / "r").string() +
           "/ names a folder, not a file; nothing was run\n"},
      {"--junit " + (dir_ / "a.txt").string() + " --markdown " + (dir_ / "." / "a.txt").string(),
       "twistbench compare: --junit and --markdown name one file (" + (dir_ / "a.txt").string() +
           "); choose two; nothing was run\n"},
      {"--markdown " + (out / "compare.md").string(),
       "twistbench compare: --markdown: " + (out / "compare.md").string() +
           " is the compare.md of --out; choose another file; nothing was run\n"},
  };
  for (const Case& c : cases) {
    const CliResult r = RunCli(base + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  EXPECT_FALSE(fs::exists(dir_ / "a.txt"));
}

// compare writes the files it is given, making the folders above them, says where they are, and
// keeps its exit code: 1 for a suite with a check that cannot hold
TEST_F(CliTest, CompareWritesJunitAndMarkdownFiles) {
  const std::string suite = std::string(TWISTBENCH_SOURCE_DIR) + "/tests/data/compare/fail.yaml";
  const fs::path junit = dir_ / "reports" / "junit.xml", md = dir_ / "summary.md";
  const CliResult r = RunCli("compare " + suite + " -j2 --out " + (dir_ / "out").string() +
                             " --junit " + junit.string() + " --markdown " + md.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("twistbench compare: JUnit XML in " + junit.string() + "\n"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("twistbench compare: markdown in " + md.string() + "\n"),
            std::string::npos)
      << r.output;
  const std::string xml = ReadFile(junit);
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"twistbench "
                      "compare fast_fail\" tests=\"10\" failures=\"2\" errors=\"0\" time=\"",
                      0),
            0u)
      << xml;
  EXPECT_EQ(ReadFile(md), ReadFile(dir_ / "out" / "compare.md"));
  EXPECT_NE(ReadFile(md).find("| `stsmc.rms_Lh_e_m < 0` |"), std::string::npos);
}

// a CI file written into the comparison's own folder does not make it foreign: the folder says
// it is a comparison's, and the next run into it takes it again
TEST_F(CliTest, CompareTakesItsFolderAgainWithTheCiFilesItWroteThere) {
  const std::string suite = std::string(TWISTBENCH_SOURCE_DIR) + "/tests/data/compare/pass.yaml";
  const fs::path out = dir_ / "out";
  const std::string command = "compare " + suite + " -j2 --out " + out.string() + " --junit " +
                              (out / "junit.xml").string();
  ASSERT_EQ(RunCli(command).exit_code, 0);
  EXPECT_EQ(ReadFile(out / ".twistbench-kind"), "compare\n");
  const CliResult again = RunCli(command);
  EXPECT_EQ(again.exit_code, 0) << again.output;
}

}  // namespace
