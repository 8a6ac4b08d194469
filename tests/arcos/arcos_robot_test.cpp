// The arcos HAL backend (client side): against the in-process server over loopback, against
// nothing (a clear error), and driving `twistbench serve` started as a child process while
// tracking paper_path close to the in-process run. Loopback only; every wait is bounded.
#include "sim/arcos/arcos_robot.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include <gtest/gtest.h>

#include "sim/arcos/arcos_server.hpp"
#include "sim/arcos/firmware.hpp"
#include "sim/arcos/sip.hpp"
#include "sim/identify/identify.hpp"
#include "sim/kinematic/kinematic_robot.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"

namespace twistbench::arcos {
namespace {

const std::string kSourceDir = TWISTBENCH_SOURCE_DIR;

// a kinematic robot at `start` served in a thread on a free loopback port
struct InProcessServer {
  explicit InProcessServer(const Pose2& start) : robot(DriveGeometry{}, start) {
    ServerConfig config;
    config.port = 0;
    config.speed = 4.0;
    config.log = [](const std::string&) {};
    server = std::make_unique<ArcosServer>(config, robot, robot);
    ok = server->Listen().ok;
    thread = std::thread([this] {
      server->Serve(
          [this](const ServerSample& sample) {
            std::lock_guard lock(mutex);
            latest = sample.true_pose;
          },
          &stop);
    });
  }
  // the simulation's pose at the latest SIP time (the plant is the server thread's)
  Pose2 Truth() {
    std::lock_guard lock(mutex);
    return latest;
  }
  ~InProcessServer() {
    stop = true;
    thread.join();
  }
  KinematicRobot robot;
  std::unique_ptr<ArcosServer> server;
  std::atomic<bool> stop{false};
  std::thread thread;
  std::mutex mutex;
  Pose2 latest;
  bool ok = false;
};

ArcosRobotConfig ClientConfig(int port, const Pose2& initial) {
  ArcosRobotConfig c;
  c.port = port;
  c.timeout_s = 1.0;
  c.initial_pose = initial;
  return c;
}

// drives `command` for wall_s seconds, writing every 25 ms; the last reading
SensorState DriveFor(ArcosRobot& robot, const WheelSpeeds& command, double wall_s) {
  SensorState last;
  const auto end =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(wall_s * 1000));
  while (std::chrono::steady_clock::now() < end) {
    EXPECT_TRUE(robot.Write(0, command).ok);
    EXPECT_TRUE(robot.Read(0, last).ok);
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
  }
  return last;
}

TEST(ArcosRobotTest, HandshakesDrivesAndReportsThePose) {
  const Pose2 start{1.0, -2.0, 0.5};
  InProcessServer served(start);
  ASSERT_TRUE(served.ok);
  Pose2 from = start;
  for (const DriveCommand mode : {DriveCommand::kVelRvel, DriveCommand::kVel2}) {
    // each session's odometry starts where the robot stands (the last one stopped it)
    ArcosRobotConfig config = ClientConfig(served.server->port(), from);
    config.command = mode;
    ArcosRobot robot(config);
    ASSERT_TRUE(robot.Configure().ok);
    EXPECT_EQ(robot.robot_class(), "Pioneer");
    EXPECT_EQ(robot.robot_subclass(), "p3dx-sh");
    ASSERT_TRUE(robot.Activate().ok);
    // 0.4 m/s straight (VEL2: exactly 20 steps of 20 mm/s per wheel)
    const double w = 0.4 / DriveGeometry{}.wheel_radius_m;
    const SensorState s = DriveFor(robot, {w, w}, 0.5);
    ASSERT_TRUE(s.has_reported_pose);
    EXPECT_NEAR(s.wheel_speeds.left_radps, w, 1e-3 / DriveGeometry{}.wheel_radius_m);
    // the reported pose is the simulation's, up to one SIP of motion (0.04 m) and 1 mm
    const Pose2 truth = served.Truth();
    EXPECT_NEAR(s.reported_pose.x_m, truth.x_m, 0.05);
    EXPECT_NEAR(s.reported_pose.y_m, truth.y_m, 0.05);
    EXPECT_NEAR(s.reported_pose.theta_rad, truth.theta_rad, 2e-3);
    // moving along the heading 0.5 rad
    EXPECT_GT(std::hypot(truth.x_m - from.x_m, truth.y_m - from.y_m), 0.3);
    EXPECT_NEAR(std::atan2(truth.y_m - from.y_m, truth.x_m - from.x_m), 0.5, 1e-2);
    EXPECT_TRUE(robot.Deactivate().ok);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    from = served.Truth();
  }
}

// a link that dies shows at the next Read(), not only at the next Write()
TEST(ArcosRobotTest, ADeadLinkIsAReadError) {
  auto served = std::make_unique<InProcessServer>(Pose2{});
  ASSERT_TRUE(served->ok);
  ArcosRobotConfig config = ClientConfig(served->server->port(), Pose2{});
  config.timeout_s = 0.3;
  ArcosRobot robot(config);
  ASSERT_TRUE(robot.Configure().ok);
  ASSERT_TRUE(robot.Activate().ok);
  SensorState s;
  EXPECT_TRUE(robot.Read(0.0, s).ok);
  served.reset();  // the robot goes away
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const HalStatus st = robot.Read(0.5, s);
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.message.find("no SIP from"), std::string::npos) << st.message;
}

// robot.firmware on a real robot: the limits go to its firmware as SETA/SETRA/SETV/SETRV after
// OPEN; here SETV 300 mm/s caps a 0.6 m/s command that the default 1.0 m/s cap would pass
TEST(ArcosRobotTest, SendsTheScenariosFirmwareLimits) {
  InProcessServer served(Pose2{});
  ASSERT_TRUE(served.ok);
  ArcosRobotConfig config = ClientConfig(served.server->port(), Pose2{});
  FirmwareLimits limits;
  limits.trans_accel_mps2 = 1.0;
  limits.trans_vel_max_mps = 0.3;
  config.firmware_limits = limits;
  ArcosRobot robot(config);
  ASSERT_TRUE(robot.Configure().ok);
  ASSERT_TRUE(robot.Activate().ok);
  const double w = 0.6 / DriveGeometry{}.wheel_radius_m;
  const SensorState s = DriveFor(robot, {w, w}, 1.0);
  // the SIP's wheel speeds come in 1 mm/s
  EXPECT_NEAR(s.wheel_speeds.left_radps * DriveGeometry{}.wheel_radius_m, 0.3, 2e-3);
  EXPECT_NEAR(s.wheel_speeds.right_radps * DriveGeometry{}.wheel_radius_m, 0.3, 2e-3);
  EXPECT_TRUE(robot.Deactivate().ok);
}

// the serial link, as on the robot itself: a pseudo-terminal stands for the port; on its other
// side a thread plays the robot's firmware (handshake, commands, a SIP every 100 ms)
TEST(ArcosRobotTest, DrivesARobotOverASerialPort) {
  int master = -1, slave = -1;
  char name[256] = {0};
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  termios raw{};
  tcgetattr(master, &raw);
  cfmakeraw(&raw);
  tcsetattr(master, TCSANOW, &raw);
  std::atomic<bool> stop{false};
  std::atomic<int> commands_seen{0};
  std::atomic<double> v_seen{0.0};
  std::thread robot_side([&] {
    FirmwareConfig fc;
    Firmware firmware(fc);
    PacketReceiver receiver;
    double t = 0.0;
    int x_mm = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (!stop && std::chrono::steady_clock::now() < deadline) {
      pollfd p{master, POLLIN, 0};
      if (poll(&p, 1, 10) > 0) {
        std::uint8_t buf[512];
        const ssize_t n = read(master, buf, sizeof buf);
        if (n > 0) receiver.Feed(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(n)));
      }
      while (auto payload = receiver.Next()) {
        ++commands_seen;
        for (const Bytes& packet : firmware.Handle(*payload, t, 0.0)) {
          ASSERT_EQ(write(master, packet.data(), packet.size()),
                    static_cast<ssize_t>(packet.size()));
        }
      }
      // every 100 ms: move by the firmware's velocity and report it
      const double now = t + 0.01;
      if (static_cast<int>(now / 0.1) != static_cast<int>(t / 0.1) && firmware.open()) {
        const Twist2 v = firmware.Update(now, 0.1, 0.0);
        v_seen = v.v_mps;
        x_mm += static_cast<int>(std::lround(v.v_mps * 100.0));
        Sip sip = firmware.SipTemplate();
        sip.x_mm = x_mm;
        const Bytes packet = EncodePacket(BuildSipPayload(sip));
        ASSERT_EQ(write(master, packet.data(), packet.size()), static_cast<ssize_t>(packet.size()));
      }
      t = now;
    }
  });
  ArcosRobotConfig config;
  config.device = name;
  config.baud = 115200;
  config.timeout_s = 2.0;
  ArcosRobot robot(config);
  // the robot thread is stopped and joined however this test ends
  struct Join {
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      if (t.joinable()) t.join();
    }
  } join{stop, robot_side};
  const HalStatus configured = robot.Configure();
  ASSERT_TRUE(configured.ok) << configured.message;
  const HalStatus activated = robot.Activate();
  ASSERT_TRUE(activated.ok) << activated.message;
  EXPECT_EQ(robot.robot_class(), "Pioneer");
  // forward at 0.2 m/s: the firmware sees the commands and the reported pose moves ahead
  const SensorState s = DriveFor(robot, WheelSpeedsFromTwist({0.2, 0.0}, DriveGeometry{}), 1.5);
  EXPECT_GT(commands_seen.load(), 10);
  EXPECT_GT(v_seen.load(), 0.1);
  EXPECT_GT(s.reported_pose.x_m, 0.01);
  robot.Deactivate();
  stop = true;
  robot_side.join();
  close(slave);
  close(master);
  // a path that is not a serial port is a clear error
  ArcosRobotConfig bad;
  bad.device = "/dev/null";
  ArcosRobot not_serial(bad);
  const HalStatus st = not_serial.Configure();
  EXPECT_FALSE(st.ok);
  EXPECT_NE(st.message.find("/dev/null is not a serial port"), std::string::npos) << st.message;
}

TEST(ArcosRobotTest, NoAnswerIsAClearError) {
  // a port that listens but never speaks ARCOS
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  ASSERT_EQ(listen(fd, 1), 0);
  socklen_t len = sizeof(addr);
  getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  ArcosRobotConfig config = ClientConfig(port, {});
  config.timeout_s = 0.5;
  ArcosRobot silent(config);
  const HalStatus st = silent.Configure();
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.message,
            "no answer from 127.0.0.1:" + std::to_string(port) + " to SYNC0 within 0.5 s");
  close(fd);

  // nothing listening at all: the run fails with the reason
  LoadResult loaded =
      LoadScenario(kSourceDir + "/tests/arcos/paper_path_arcos.yaml",
                   {"robot.arcos.port=" + std::to_string(port), "robot.arcos.timeout_s=0.5"});
  ASSERT_TRUE(loaded.errors.empty()) << loaded.errors.front().Format();
  const RunResult run = RunScenario(*loaded.scenario);
  EXPECT_EQ(run.status, RunStatus::kFailed);
  EXPECT_EQ(run.reason, "robot configure: cannot connect to 127.0.0.1:" + std::to_string(port) +
                            ": Connection refused");
}

// `twistbench serve SCENARIO --port 0 --speed S --out DIR` as a child; its port from stdout
class ServeProcess {
 public:
  ServeProcess(const std::string& scenario, double speed, const std::string& set,
               const std::string& out)
      : ServeProcess(scenario, speed, std::vector<std::string>{set}, out) {}
  ServeProcess(const std::string& scenario, double speed, const std::vector<std::string>& sets,
               const std::string& out) {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(pipe_fds[1], STDOUT_FILENO);
      close(pipe_fds[0]);
      // speed 0: in lockstep, on no wall clock
      const std::string speed_text = std::to_string(speed);
      std::vector<std::string> args = {TWISTBENCH_CLI, "serve", scenario, "--port", "0"};
      if (speed > 0.0) {
        args.emplace_back("--speed");
        args.push_back(speed_text);
      } else {
        args.emplace_back("--lockstep");
      }
      for (const std::string& set : sets) {
        args.push_back("--set");
        args.push_back(set);
      }
      for (const char* a : {"--out", out.c_str(), "-q"}) args.emplace_back(a);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(TWISTBENCH_CLI, argv.data());
      _exit(127);
    }
    close(pipe_fds[1]);
    // the "listening on 127.0.0.1:PORT" line, within 10 s
    std::string text;
    const std::regex listening("listening on 127\\.0\\.0\\.1:([0-9]+)");
    std::smatch m;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < deadline && !std::regex_search(text, m, listening)) {
      pollfd p{pipe_fds[0], POLLIN, 0};
      if (poll(&p, 1, 100) <= 0) continue;
      char buf[256];
      const ssize_t n = read(pipe_fds[0], buf, sizeof(buf));
      if (n <= 0) break;
      text.append(buf, static_cast<std::size_t>(n));
    }
    if (std::regex_search(text, m, listening)) port_ = std::stoi(m[1]);
    close(pipe_fds[0]);
  }
  // the child's exit code, waiting up to timeout_s (then SIGTERM to it, by its pid)
  int Wait(double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::milliseconds(static_cast<int>(timeout_s * 1000));
    int status = 0;
    while (pid_ > 0 && std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, &status, 0);
      pid_ = -1;
    }
    return -2;
  }
  ~ServeProcess() { Wait(0.0); }
  int port() const { return port_; }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

// paper_path as an ARIA client of `serve` sees it: the arcos backend on serve's port and speed
// the arcos client of `serve`: at its speed, or (speed 0) in lockstep with it
LoadResult LoadClient(const ServeProcess& serve, double speed, std::vector<std::string> sets) {
  sets.push_back("robot.arcos.port=" + std::to_string(serve.port()));
  sets.push_back(speed > 0.0 ? "robot.arcos.speed=" + std::to_string(speed)
                             : std::string("robot.arcos.clock=lockstep"));
  return LoadScenario(kSourceDir + "/tests/arcos/paper_path_arcos.yaml", sets);
}

constexpr double kLockstep = 0.0;

// the paper's path run in process, what the runs over the wire are measured against
RunResult PaperPathInProcess(const std::vector<std::string>& sets) {
  const LoadResult local = LoadScenario(kSourceDir + "/scenarios/paper_path.yaml", sets);
  EXPECT_TRUE(local.errors.empty());
  return local.scenario ? RunScenario(*local.scenario) : RunResult{};
}

// in lockstep (no wall clock) the whole paper path over the wire is the in-process run but for
// what the wire itself adds: the SIP's 1 mm and 1 mm/s, the commands' 1 mm/s and 1 deg/s, and
// the served firmware's cycle. Measured: RMS Lh_e 16.815 mm against 16.828 mm in process, max
// 95.59 against 96.23 mm, RMS phi_e 0.04460 against 0.04454 rad, max 0.2062 against 0.2077 rad
// (about 2 s of wall clock for 115 s). Bounds: 0.5 mm RMS, 3 mm max, 0.002 rad RMS, 0.01 rad max.
// The same run again is the same, byte for byte, on a loaded machine or not.
TEST(ArcosRobotTest, TracksPaperPathThroughServeInLockstepAsInProcess) {
  const auto over_wire = [](const std::string& out) {
    ServeProcess serve(kSourceDir + "/scenarios/paper_path.yaml", kLockstep,
                       std::vector<std::string>{}, out);
    EXPECT_GT(serve.port(), 0);
    LoadResult arcos = LoadClient(serve, kLockstep, {});
    EXPECT_TRUE(arcos.errors.empty()) << arcos.errors.front().Format();
    RunResult run = RunScenario(*arcos.scenario);
    EXPECT_EQ(serve.Wait(30.0), 0);
    return std::make_pair(run, FormatLogCsv(run));
  };
  const auto [wire, wire_log] = over_wire(::testing::TempDir() + "arcos_lockstep_a");
  ASSERT_EQ(wire.status, RunStatus::kOk) << wire.reason;
  EXPECT_EQ(over_wire(::testing::TempDir() + "arcos_lockstep_b").second, wire_log);

  const RunResult in_process = PaperPathInProcess({});
  ASSERT_EQ(in_process.status, RunStatus::kOk);
  ASSERT_EQ(wire.rows.size(), in_process.rows.size());
  const RunMetrics& a = wire.metrics;
  const RunMetrics& b = in_process.metrics;
  EXPECT_NEAR(a.channel[0].rms, b.channel[0].rms, 0.0005);
  EXPECT_NEAR(a.channel[0].max_abs, b.channel[0].max_abs, 0.003);
  EXPECT_NEAR(a.channel[1].rms, b.channel[1].rms, 0.002);
  EXPECT_NEAR(a.channel[1].max_abs, b.channel[1].max_abs, 0.01);
  // and serve recorded it
  EXPECT_TRUE(std::filesystem::exists(::testing::TempDir() + "arcos_lockstep_a/log.csv"));
}

// a law written in Python drives a robot over ARCOS as the built-in law does: the paper's
// STSMC in Python (scenarios/laws/stsmc.py, the paper's gains by default) against `serve` in
// lockstep gives the built-in stsmc's log, byte for byte
TEST(ArcosRobotTest, APythonLawDrivesServeAsTheBuiltInLawDoes) {
  const auto over_wire = [](const std::string& out, const std::vector<std::string>& sets) {
    ServeProcess serve(kSourceDir + "/scenarios/paper_path.yaml", kLockstep,
                       std::vector<std::string>{}, out);
    EXPECT_GT(serve.port(), 0);
    LoadResult arcos = LoadClient(serve, kLockstep, sets);
    EXPECT_TRUE(arcos.errors.empty()) << arcos.errors.front().Format();
    RunResult run = RunScenario(*arcos.scenario);
    EXPECT_EQ(serve.Wait(30.0), 0);
    EXPECT_EQ(run.status, RunStatus::kOk) << run.reason;
    return FormatLogCsv(run);
  };
  const std::string builtin = over_wire(::testing::TempDir() + "arcos_python_a", {});
  const std::string python =
      over_wire(::testing::TempDir() + "arcos_python_b",
                {"controller.type=python",
                 "controller.python.module=" + kSourceDir + "/scenarios/laws/stsmc.py",
                 "controller.python.class=Stsmc"});
  EXPECT_GT(builtin.size(), 100000u);
  EXPECT_EQ(python, builtin);
}

// the one test on the wall clock (both sides pace to it), a smoke test: the first 20 s of the
// paper path in real time arrive whole and keep the formation. How close they come depends on
// the machine's load, since a late command costs heading in the corners: RMS phi_e was 0.065
// and 0.069 rad with `stress-ng --cpu 2` and the suite beside it, 0.150 rad once in CI beside
// the suite's heaviest tests, 0.176 rad at 2.5x, against 0.049 rad in process; RMS Lh_e stayed
// within 2 mm of the in-process 46.9 mm. So the bounds are what no load has come near: Lh_e
// within 50 mm RMS and 250 mm max of the in-process run, phi_e under 0.5 rad RMS. The lockstep
// test above is the one that measures the wire.
TEST(ArcosRobotTest, TracksPaperPathThroughServeOnTheWallClock) {
  constexpr double kSpeed = 1.0;
  const std::string duration = "duration_s=20";
  const std::string out = ::testing::TempDir() + "arcos_serve_paper_path";
  ServeProcess serve(kSourceDir + "/scenarios/paper_path.yaml", kSpeed, duration, out);
  ASSERT_GT(serve.port(), 0);
  LoadResult arcos = LoadClient(serve, kSpeed, {duration});
  ASSERT_TRUE(arcos.errors.empty()) << arcos.errors.front().Format();
  const RunResult over_wire = RunScenario(*arcos.scenario);
  EXPECT_EQ(serve.Wait(10.0), 0);
  ASSERT_EQ(over_wire.status, RunStatus::kOk) << over_wire.reason;
  const RunResult in_process = PaperPathInProcess({duration});
  ASSERT_EQ(in_process.status, RunStatus::kOk);
  ASSERT_EQ(over_wire.rows.size(), in_process.rows.size());
  const RunMetrics& a = over_wire.metrics;
  const RunMetrics& b = in_process.metrics;
  EXPECT_LT(a.channel[0].rms, b.channel[0].rms + 0.05);
  EXPECT_LT(a.channel[0].max_abs, b.channel[0].max_abs + 0.25);
  EXPECT_LT(a.channel[1].rms, 0.5);
  EXPECT_TRUE(std::filesystem::exists(out + "/metrics.json"));
}

// identification over the wire, as of a real robot: the open-loop steps sent by the arcos
// backend to `serve`'s robot, the client's own log (the SIP's velocities) fitted, in lockstep
// (no wall clock, so a slow machine changes nothing). The wire adds 1 mm/s and 1 deg/s
// quantisation; the fit must still see the in-process robot's lag within 0.15 s.
TEST(ArcosRobotTest, IdentifiesTheServedRobotFromTheClientsLog) {
  constexpr double kSpeed = kLockstep;
  const std::string steps = kSourceDir + "/scenarios/identify/steps.yaml";
  const std::string duration = "duration_s=40";
  const std::string robot = "robot.backend=kinematic";
  const std::string out = ::testing::TempDir() + "arcos_serve_identify";
  ServeProcess serve(steps, kSpeed, std::vector<std::string>{duration, robot}, out);
  ASSERT_GT(serve.port(), 0);
  LoadResult client = LoadScenario(
      steps, {duration, "robot.backend=arcos", "robot.arcos.port=" + std::to_string(serve.port()),
              "robot.arcos.clock=lockstep"});
  ASSERT_TRUE(client.errors.empty()) << client.errors.front().Format();
  const RunResult wire = RunScenario(*client.scenario);
  EXPECT_EQ(serve.Wait(10.0), 0);
  ASSERT_EQ(wire.status, RunStatus::kOk) << wire.reason;
  LoadResult local = LoadScenario(steps, {duration, robot});
  ASSERT_TRUE(local.errors.empty());
  const RunResult in_process = RunScenario(*local.scenario);
  const auto samples = [](const RunResult& r) {
    identify::Samples s;
    for (const LogRow& row : r.rows) {
      s.t_s.push_back(row.t_s);
      s.v_cmd_mps.push_back(row.control.command.v_mps);
      s.w_cmd_radps.push_back(row.control.command.w_radps);
      s.v_mps.push_back(row.robot_twist.v_mps);
      s.w_radps.push_back(row.robot_twist.w_radps);
    }
    return s;
  };
  std::string why;
  const auto a = identify::Identify(samples(wire), {}, why);
  ASSERT_TRUE(a.has_value()) << why;
  const auto b = identify::Identify(samples(in_process), {}, why);
  ASSERT_TRUE(b.has_value()) << why;
  EXPECT_NEAR(a->tau_v_s, b->tau_v_s, 0.15);
  EXPECT_NEAR(a->tau_w_s, b->tau_w_s, 0.15);
  EXPECT_NEAR(a->gain_v, b->gain_v, 0.05);
  EXPECT_NEAR(a->gain_w, b->gain_w, 0.05);
}

// a client that falls behind (capped at 0.1 m/s on a 0.5 m/s reference) loses the robot: serve,
// which cannot stop the client, records the run as lost and exits 1; the client's own run ends
// as lost too (16 s in lockstep)
TEST(ArcosRobotTest, ServeRecordsALostRobotAsLost) {
  constexpr double kSpeed = kLockstep;
  const std::string duration = "duration_s=16";
  const std::string out = ::testing::TempDir() + "arcos_serve_lost";
  ServeProcess serve(kSourceDir + "/scenarios/paper_path.yaml", kSpeed, duration, out);
  ASSERT_GT(serve.port(), 0);
  LoadResult arcos = LoadClient(serve, kSpeed, {duration, "controller.limits.v_max_mps=0.1"});
  ASSERT_TRUE(arcos.errors.empty()) << arcos.errors.front().Format();
  const RunResult client = RunScenario(*arcos.scenario);
  EXPECT_EQ(client.status, RunStatus::kLost) << client.reason;
  EXPECT_EQ(serve.Wait(15.0), 1);
  std::ifstream metrics(out + "/metrics.json");
  std::stringstream text;
  text << metrics.rdbuf();
  EXPECT_NE(text.str().find("\"status\": \"lost\""), std::string::npos) << text.str();
}

}  // namespace
}  // namespace twistbench::arcos
