// The robot side over a real loopback socket: a scripted client does the handshake, drives with
// VEL/RVEL and VEL2 and reads SIPs that must match the simulation; a second client is refused;
// fuzzed byte streams never crash the server; a connection that never opens or falls silent is
// closed after its timeout; the record stops at its cap. Every loop is bounded in count and time.
#include "sim/arcos/arcos_server.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "arcos/loopback_client.hpp"
#include "sim/arcos/commands.hpp"
#include "sim/arcos/sip.hpp"
#include "sim/kinematic/kinematic_robot.hpp"

namespace twistbench::arcos {
namespace {

using testing::LoopbackClient;

// a kinematic robot served on a free loopback port, in a thread, until stopped (or until its
// Serve() returns by itself); `tweak` changes the config before the server is made
class ServedRobot {
 public:
  explicit ServedRobot(double speed, double duration_s = 60.0,
                       const std::function<void(ServerConfig&)>& tweak = {})
      : robot_(DriveGeometry{}, Pose2{}) {
    ServerConfig config;
    config.port = 0;
    config.speed = speed;
    config.duration_s = duration_s;
    if (tweak) tweak(config);
    config.log = [this](const std::string& line) {
      std::lock_guard lock(mutex_);
      log_.push_back(line);
    };
    server_ = std::make_unique<ArcosServer>(config, robot_, robot_);
    ok_ = server_->Listen().ok;
    thread_ = std::thread([this] {
      server_->Serve(
          [this](const ServerSample& s) {
            std::lock_guard lock(mutex_);
            samples_.push_back(s);
          },
          &stop_);
      finished_ = true;
    });
  }
  ~ServedRobot() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return ok_; }
  // Serve() has returned
  bool finished() const { return finished_; }
  // whether some log line contains `text`
  bool Logged(const std::string& text) {
    std::lock_guard lock(mutex_);
    return std::any_of(log_.begin(), log_.end(), [&](const std::string& line) {
      return line.find(text) != std::string::npos;
    });
  }
  int port() const { return server_->port(); }
  const ArcosServer& server() const { return *server_; }
  std::vector<ServerSample> samples() {
    std::lock_guard lock(mutex_);
    return samples_;
  }
  std::vector<std::string> log() {
    std::lock_guard lock(mutex_);
    return log_;
  }

 private:
  KinematicRobot robot_;
  std::unique_ptr<ArcosServer> server_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::vector<ServerSample> samples_;
  std::vector<std::string> log_;
  bool ok_ = false;
};

// SYNC0/1/2 and OPEN; the SYNC2 reply's text
std::optional<std::string> Handshake(LoopbackClient& c) {
  for (std::uint8_t sync : {kSync0, kSync1}) {
    c.Send(EncodeCommand(sync));
    const auto echo = c.Next(2.0);
    if (!echo || *echo != Bytes{sync}) return std::nullopt;
  }
  c.Send(EncodeCommand(kSync2));
  const auto names = c.Next(2.0);
  if (!names || names->empty() || (*names)[0] != kSync2) return std::nullopt;
  c.Send(EncodeCommand(kOpen));
  c.Send(EncodeIntCommand(kEnable, 1));
  return std::string(names->begin() + 1, names->end());
}

// reads SIPs for wall_s seconds, resending `command` every 50 ms (the watchdog)
std::vector<Sip> Drive(LoopbackClient& c, const std::vector<Bytes>& commands, double wall_s) {
  std::vector<Sip> sips;
  const auto end =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<int>(wall_s * 1000));
  auto next_send = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < end) {
    if (std::chrono::steady_clock::now() >= next_send) {
      for (const Bytes& b : commands) c.Send(b);
      next_send += std::chrono::milliseconds(50);
    }
    if (auto p = c.Next(0.02)) {
      if (auto sip = ParseSipPayload(*p)) sips.push_back(*sip);
    }
  }
  return sips;
}

TEST(ArcosServerTest, ScriptedClientDrivesAndSipsMatchTheSimulation) {
  ServedRobot served(/*speed=*/5.0);
  ASSERT_TRUE(served.ok());
  LoopbackClient c(served.port());
  ASSERT_TRUE(c.connected());
  const auto names = Handshake(c);
  ASSERT_TRUE(names);
  EXPECT_EQ(*names, std::string("twistbench\0Pioneer\0p3dx-sh\0", 27));

  // VEL 300 + RVEL 0 for ~2.5 s simulated (0.5 s wall at 5x), then VEL2 spin, then CLOSE
  std::vector<Sip> sips = Drive(c, {EncodeIntCommand(kVel, 300), EncodeIntCommand(kRVel, 0)}, 0.5);
  const std::size_t straight = sips.size();
  const std::vector<Sip> spin = Drive(c, {EncodeIntCommand(kVel2, (-5 & 0xFF) | (5 << 8))}, 0.3);
  sips.insert(sips.end(), spin.begin(), spin.end());
  c.Send(EncodeCommand(kClose));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  served.Stop();

  // about 10 SIPs per simulated second
  ASSERT_GT(straight, 15u);
  ASSERT_GT(spin.size(), 8u);
  // the straight leg reached VEL 300 after its 1 s ramp at 0.3 m/s^2
  EXPECT_EQ(sips[straight - 1].left_mm_s, 300);
  EXPECT_EQ(sips[straight - 1].right_mm_s, 300);
  EXPECT_GT(sips[straight - 1].x_mm, 300);
  // VEL2 high byte +5 (left), low byte -5 (right): a clockwise spin at 100 mm/s per wheel
  EXPECT_EQ(spin.back().left_mm_s, 100);
  EXPECT_EQ(spin.back().right_mm_s, -100);
  EXPECT_LT(spin.back().rot_vel_ddeg_s, 0);

  // every SIP is the simulation's pose at its time, to the wire's resolution (1 mm, 2 pi/4096)
  std::vector<ServerSample> open;
  for (const ServerSample& s : served.samples()) {
    if (s.client_open) open.push_back(s);
  }
  ASSERT_GE(open.size(), sips.size());
  for (std::size_t i = 0; i < sips.size(); ++i) {
    const Pose2& p = open[i].true_pose;  // odometry origin = W (no SETO sent)
    EXPECT_EQ(sips[i].x_mm, std::lround(p.x_m * 1000) & 0x7FFF) << i;
    EXPECT_EQ(sips[i].y_mm, std::lround(p.y_m * 1000) & 0x7FFF) << i;
    EXPECT_NEAR(sips[i].theta, WrapAngle(p.theta_rad) / (2 * std::numbers::pi) * 4096, 0.5) << i;
  }
}

TEST(ArcosServerTest, EstopHaltsAtOnceAndSetoZeroesTheOdometry) {
  ServedRobot served(/*speed=*/5.0);
  ASSERT_TRUE(served.ok());
  LoopbackClient c(served.port());
  ASSERT_TRUE(Handshake(c));
  c.Send(EncodeIntCommand(kRVel, 30));
  const std::vector<Sip> moving = Drive(c, {EncodeIntCommand(kVel, 300)}, 0.4);
  ASSERT_FALSE(moving.empty());
  EXPECT_NE(moving.back().x_mm, 0);
  c.Send(EncodeCommand(kEStop));
  c.Send(EncodeCommand(kSetO));
  const std::vector<Sip> after = Drive(c, {EncodeCommand(kPulse)}, 0.2);
  ASSERT_FALSE(after.empty());
  EXPECT_FALSE(after.back().moving);
  EXPECT_EQ(after.back().left_mm_s, 0);
  EXPECT_EQ(after.back().x_mm, 0);
  EXPECT_EQ(after.back().y_mm, 0);
  EXPECT_EQ(after.back().theta, 0);
  c.Close();
  served.Stop();
}

TEST(ArcosServerTest, SecondClientIsRefusedAndDisconnectStopsTheRobot) {
  ServedRobot served(/*speed=*/5.0);
  ASSERT_TRUE(served.ok());
  {
    LoopbackClient first(served.port());
    ASSERT_TRUE(Handshake(first));
    Drive(first, {EncodeIntCommand(kVel, 200)}, 0.2);
    LoopbackClient second(served.port());
    ASSERT_TRUE(second.connected());  // accepted by the kernel, then closed by the server
    EXPECT_FALSE(second.Next(1.0));
    EXPECT_TRUE(second.closed());
  }  // the first client disconnects while driving
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  served.Stop();
  EXPECT_EQ(served.server().stats().refused_clients, 1);
  const auto samples = served.samples();
  ASSERT_FALSE(samples.empty());
  EXPECT_FALSE(samples.back().client_open);
  EXPECT_EQ(samples.back().commanded.v_mps, 0.0);
  bool logged = false;
  for (const std::string& line : served.log()) {
    logged = logged || line.find("refused a second client") != std::string::npos;
  }
  EXPECT_TRUE(logged);
}

TEST(ArcosServerTest, FuzzedByteStreamsNeverCrashTheServer) {
  ServedRobot served(/*speed=*/5.0);
  ASSERT_TRUE(served.ok());
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255), len(1, 64), kind(0, 3);
  // bounded: 3000 random buffers over 30 connections, some shaped like packets
  for (int conn = 0; conn < 30; ++conn) {
    LoopbackClient c(served.port());
    ASSERT_TRUE(c.connected());
    if (conn % 3 == 0) Handshake(c);
    for (int i = 0; i < 100; ++i) {
      Bytes b(static_cast<std::size_t>(len(rng)));
      for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
      if (kind(rng) == 0) {
        b = EncodePacket(b);  // a well-formed packet with a random payload
      } else if (kind(rng) == 1) {
        b.insert(b.begin(), {kHeader0, kHeader1});  // a header with random rest
      }
      c.Send(b);
    }
  }
  // still serving: a clean client gets the handshake and a SIP (tried 3 times: a client that
  // arrives before the server has read the last fuzzer's disconnect is refused as a second one)
  std::unique_ptr<LoopbackClient> clean;
  for (int attempt = 0; attempt < 3 && !clean; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    clean = std::make_unique<LoopbackClient>(served.port());
    if (!Handshake(*clean)) clean.reset();
  }
  ASSERT_TRUE(clean);
  LoopbackClient& c = *clean;
  bool sip = false;
  for (int i = 0; i < 50 && !sip; ++i) {
    if (auto p = c.Next(0.1)) sip = ParseSipPayload(*p).has_value();
  }
  EXPECT_TRUE(sip);
  c.Close();
  served.Stop();
  const ServerStats& stats = served.server().stats();
  EXPECT_GT(stats.wire.bad_checksums + stats.wire.bad_counts + stats.wire.truncated, 0);
  EXPECT_GT(stats.firmware.unknown_commands, 0);
}

// seconds since `t0`
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// waits up to timeout_s for the server to close `c`, reading (and dropping) what it sends
bool ClosedWithin(LoopbackClient& c, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!c.closed() && Since(t0) < timeout_s) c.Next(0.05);
  return c.closed();
}

// a connection that never completes the handshake (here: SYNC0 and nothing after) holds the
// one slot only until the handshake timeout; then the real client is accepted and served
TEST(ArcosServerTest, AConnectionThatNeverOpensIsClosedAfterTheHandshakeTimeout) {
  ServedRobot served(/*speed=*/5.0, 60.0,
                     [](ServerConfig& config) { config.handshake_timeout_s = 0.3; });
  ASSERT_TRUE(served.ok());
  const auto t0 = std::chrono::steady_clock::now();
  LoopbackClient stuck(served.port());
  ASSERT_TRUE(stuck.connected());
  stuck.Send(EncodeCommand(kSync0));
  ASSERT_TRUE(stuck.Next(2.0));  // the echo: the server has it as its client
  // while it holds the slot, a real client is refused
  LoopbackClient early(served.port());
  EXPECT_TRUE(ClosedWithin(early, 2.0));
  EXPECT_FALSE(stuck.closed());
  // the timeout runs from the accept, after our connect: never before 0.3 s; the upper bound
  // is the timeout plus scheduling on a loaded machine
  ASSERT_TRUE(ClosedWithin(stuck, 3.0));
  const double held_s = Since(t0);
  EXPECT_GE(held_s, 0.3);
  EXPECT_LT(held_s, 3.0);
  EXPECT_TRUE(served.Logged("did not complete the handshake within 0.3 s"));
  // the slot is free: the real client opens and gets SIPs
  LoopbackClient real(served.port());
  ASSERT_TRUE(Handshake(real));
  EXPECT_FALSE(Drive(real, {EncodeCommand(kPulse)}, 0.2).empty());
  real.Close();
  served.Stop();
  EXPECT_EQ(served.server().stats().handshake_timeouts, 1);
  EXPECT_EQ(served.server().stats().refused_clients, 1);
  EXPECT_EQ(served.server().stats().sessions, 2);
}

// after CLOSE a client is back in the handshake: staying connected without opening again is
// the same as never opening
TEST(ArcosServerTest, AClientThatSentCloseAndStaysIsClosedAfterTheHandshakeTimeout) {
  ServedRobot served(/*speed=*/5.0, 60.0,
                     [](ServerConfig& config) { config.handshake_timeout_s = 0.3; });
  ASSERT_TRUE(served.ok());
  LoopbackClient c(served.port());
  // longer than the timeout with the connection open: an open client is not timed out
  ASSERT_TRUE(Handshake(c));
  EXPECT_FALSE(Drive(c, {EncodeCommand(kPulse)}, 0.6).empty());
  EXPECT_FALSE(c.closed());
  const auto t0 = std::chrono::steady_clock::now();
  c.Send(EncodeCommand(kClose));
  ASSERT_TRUE(ClosedWithin(c, 3.0));
  EXPECT_GE(Since(t0), 0.3);  // the timeout runs from the CLOSE's arrival, after t0
  served.Stop();
  EXPECT_EQ(served.server().stats().handshake_timeouts, 1);
}

// a client that sends nothing (no PULSE) is closed after the idle timeout, as a disconnect:
// the robot stops and the record goes on; stray bytes are not packets and do not count, and a
// client that pulses is never closed
TEST(ArcosServerTest, AClientThatSendsNoPacketsIsClosedAfterTheIdleTimeout) {
  ServedRobot served(/*speed=*/5.0, 60.0,
                     [](ServerConfig& config) { config.idle_timeout_s = 0.3; });
  ASSERT_TRUE(served.ok());
  {
    // pulsing every 50 ms for 0.8 s, more than twice the timeout: still served
    LoopbackClient pulsing(served.port());
    ASSERT_TRUE(Handshake(pulsing));
    EXPECT_FALSE(Drive(pulsing, {EncodeCommand(kPulse)}, 0.8).empty());
    EXPECT_FALSE(pulsing.closed());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // its disconnect is read
  LoopbackClient c(served.port());
  ASSERT_TRUE(Handshake(c));
  // the last packet: the timeout runs from its arrival, after t0
  const auto t0 = std::chrono::steady_clock::now();
  c.Send(EncodeIntCommand(kVel, 200));
  // bytes that are no packet, every 50 ms
  while (!c.closed() && Since(t0) < 3.0) {
    c.Send(Bytes{0x01, 0x02, 0x03});
    c.Next(0.05);
  }
  ASSERT_TRUE(c.closed());
  const double idle_s = Since(t0);
  EXPECT_GE(idle_s, 0.3);
  EXPECT_LT(idle_s, 3.0);
  EXPECT_TRUE(served.Logged("sent nothing for 0.3 s; robot stopped"));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  served.Stop();
  EXPECT_EQ(served.server().stats().idle_timeouts, 1);
  // the record went on after the drop, with the robot stopped
  const auto samples = served.samples();
  ASSERT_FALSE(samples.empty());
  EXPECT_FALSE(samples.back().client_open);
  EXPECT_EQ(samples.back().commanded.v_mps, 0.0);
}

// at max_samples the serve ends by itself, with exactly that many samples; a record whose
// duration gives exactly max_samples is complete, not cut
TEST(ArcosServerTest, TheRecordEndsAtMaxSamples) {
  // at 1e6 x real time the server is always behind: every pass of its loop catches up by its
  // most, 1 s of simulated time or ten SIPs, so the cap must cut inside a pass
  ServedRobot served(/*speed=*/1e6, 60.0, [](ServerConfig& config) { config.max_samples = 5; });
  ASSERT_TRUE(served.ok());
  LoopbackClient c(served.port());
  ASSERT_TRUE(Handshake(c));
  const auto t0 = std::chrono::steady_clock::now();
  while (!served.finished() && Since(t0) < 3.0) Drive(c, {EncodeCommand(kPulse)}, 0.05);
  ASSERT_TRUE(served.finished());
  EXPECT_TRUE(ClosedWithin(c, 1.0));
  served.Stop();
  const auto samples = served.samples();
  ASSERT_EQ(samples.size(), 5u);
  EXPECT_NEAR(samples.back().t_s, 0.4, 1e-9);
  EXPECT_TRUE(served.server().stats().record_full);

  // 0.4 s of duration: 5 samples (0, 0.1, .., 0.4 s), all of the record
  ServedRobot exact(/*speed=*/5.0, 0.4, [](ServerConfig& config) { config.max_samples = 5; });
  ASSERT_TRUE(exact.ok());
  LoopbackClient e(exact.port());
  ASSERT_TRUE(Handshake(e));
  Drive(e, {EncodeCommand(kPulse)}, 0.3);
  e.Send(EncodeCommand(kClose));
  const auto t1 = std::chrono::steady_clock::now();
  while (!exact.finished() && Since(t1) < 3.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(exact.finished());
  exact.Stop();
  EXPECT_EQ(exact.samples().size(), 5u);
  EXPECT_FALSE(exact.server().stats().record_full);
}

}  // namespace
}  // namespace twistbench::arcos
