#include "sim/arcos/arcos_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "sim/arcos/commands.hpp"

namespace twistbench::arcos {

namespace {

using Clock = std::chrono::steady_clock;

void SetNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK); }

int ToUnits(double theta_rad) {
  const double u = WrapAngle(theta_rad) / (2.0 * std::numbers::pi) * kAngleUnitsPerRev;
  return std::clamp(static_cast<int>(std::lround(u)), -2048, 2047);
}

// "0.3 s"
std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", s);
  return text;
}

int Mm(double m) { return static_cast<int>(std::lround(m * 1000.0)); }

std::string Peer(int fd) {
  sockaddr_in addr{};
  socklen_t len = sizeof(addr);
  if (getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return "?";
  char text[INET_ADDRSTRLEN] = {};
  inet_ntop(AF_INET, &addr.sin_addr, text, sizeof(text));
  return std::string(text) + ":" + std::to_string(ntohs(addr.sin_port));
}

}  // namespace

ArcosServer::ArcosServer(ServerConfig config, RobotHardware& robot, SimulatedPlant& plant)
    : config_(std::move(config)), robot_(robot), plant_(plant), firmware_(config_.firmware) {}

ArcosServer::~ArcosServer() {
  if (client_fd_ >= 0) close(client_fd_);
  if (listen_fd_ >= 0) close(listen_fd_);
}

void ArcosServer::Log(const std::string& line) const {
  if (config_.log) {
    config_.log(line);
  } else {
    std::fprintf(stderr, "twistbench serve: %s\n", line.c_str());
  }
}

HalStatus ArcosServer::Listen() {
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(config_.port));
  if (config_.port < 0 || config_.port > 65535 ||
      inet_pton(AF_INET, config_.bind_address.c_str(), &addr.sin_addr) != 1) {
    return HalStatus::Error("cannot listen on " + config_.bind_address + ":" +
                            std::to_string(config_.port) + ": not an IPv4 address and port");
  }
  listen_fd_ = socket(AF_INET, SOCK_STREAM, 0);
  if (listen_fd_ < 0) return HalStatus::Error(std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      listen(listen_fd_, 4) != 0) {
    return HalStatus::Error("cannot listen on " + config_.bind_address + ":" +
                            std::to_string(config_.port) + ": " + std::strerror(errno));
  }
  SetNonBlocking(listen_fd_);
  socklen_t len = sizeof(addr);
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
  return HalStatus::Ok();
}

void ArcosServer::Accept() {
  while (true) {
    const int fd = accept(listen_fd_, nullptr, nullptr);
    if (fd < 0) return;
    if (client_fd_ >= 0) {
      ++stats_.refused_clients;
      Log("refused a second client from " + Peer(fd) + " (one client at a time)");
      close(fd);
      continue;
    }
    SetNonBlocking(fd);
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
    client_fd_ = fd;
    peer_ = Peer(fd);
    not_open_since_ = last_packet_ = Clock::now();
    ++stats_.sessions;
    receiver_.Reset();
    Log("client connected from " + peer_);
  }
}

void ArcosServer::CheckTimeouts() {
  if (client_fd_ < 0) return;
  const auto now = Clock::now();
  const auto seconds = [&](Clock::time_point since) {
    return std::chrono::duration<double>(now - since).count();
  };
  // a connection that never opens (or stays closed after CLOSE) would hold the one slot
  if (!firmware_.open() && seconds(not_open_since_) > config_.handshake_timeout_s) {
    ++stats_.handshake_timeouts;
    return DropClient(peer_ + " did not complete the handshake within " +
                      Seconds(config_.handshake_timeout_s));
  }
  // a silent client: ARIA sends at least a PULSE about every second
  if (seconds(last_packet_) > config_.idle_timeout_s) {
    ++stats_.idle_timeouts;
    DropClient(peer_ + " sent nothing for " + Seconds(config_.idle_timeout_s));
  }
}

void ArcosServer::DropClient(const std::string& why) {
  if (client_fd_ < 0) return;
  Log("client " + why + "; robot stopped");
  close(client_fd_);
  client_fd_ = -1;
  firmware_.Disconnect();
  receiver_.Reset();
}

void ArcosServer::Send(const Bytes& bytes) {
  if (client_fd_ < 0) return;
  const ssize_t n = send(client_fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) DropClient("write failed");
}

Pose2 ArcosServer::ReportedPose() const {
  // X_OB = X_WO^-1 X_WB
  const Pose2 p = plant_.GroundTruthPose();
  const double c = std::cos(X_WO_.theta_rad), s = std::sin(X_WO_.theta_rad);
  const double dx = p.x_m - X_WO_.x_m, dy = p.y_m - X_WO_.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, WrapAngle(p.theta_rad - X_WO_.theta_rad)};
}

void ArcosServer::ReadClient(double t_s) {
  std::uint8_t chunk[4096];
  // bounded: at most 64 chunks per call, the rest waits for the next poll
  for (int i = 0; i < 64 && client_fd_ >= 0; ++i) {
    const ssize_t n = recv(client_fd_, chunk, sizeof(chunk), 0);
    if (n == 0) return DropClient("disconnected");
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK) DropClient("read failed");
      return;
    }
    receiver_.Feed(std::span<const std::uint8_t>(chunk, static_cast<std::size_t>(n)));
    while (auto payload = receiver_.Next()) {
      last_packet_ = Clock::now();
      if (config_.lockstep && firmware_.open() && !payload->empty() && (*payload)[0] == kPulse) {
        ++releases_;
      }
      const bool was_open = firmware_.open();
      for (const Bytes& reply : firmware_.Handle(*payload, t_s, ReportedPose().theta_rad)) {
        Send(reply);
      }
      if (firmware_.TakeOdometryReset()) X_WO_ = plant_.GroundTruthPose();
      if (!was_open && firmware_.open()) Log("connection open");
      if (was_open && !firmware_.open()) {
        not_open_since_ = last_packet_;
        Log("client sent CLOSE; robot stopped");
      }
      if (client_fd_ < 0) return;
    }
  }
}

HalStatus ArcosServer::Serve(const std::function<void(const ServerSample&)>& on_sample,
                             const std::atomic<bool>* stop) {
  if (listen_fd_ < 0) return HalStatus::Error("Serve() before Listen()");
  const auto steps_per_cycle =
      std::max(1L, std::lround(config_.firmware.limits.cycle_s / config_.physics_dt_s));
  const double cycle_s = static_cast<double>(steps_per_cycle) * config_.physics_dt_s;
  const auto cycles_per_sip = std::max(1L, std::lround(config_.sip_period_s / cycle_s));
  const auto last_cycle = static_cast<long>(std::floor(config_.duration_s / cycle_s + 1e-9));

  if (HalStatus st = robot_.Configure(); !st.ok)
    return HalStatus::Error("configure: " + st.message);
  if (HalStatus st = robot_.Activate(); !st.ok) return HalStatus::Error("activate: " + st.message);

  bool started = false;
  Clock::time_point wall0;
  long k = 0;  // firmware cycles done since the clock started
  const auto sim_t = [&] { return static_cast<double>(k) * cycle_s; };
  HalStatus status = HalStatus::Ok();

  // one SIP (when a client is open) and one sample at the current time
  const auto report = [&] {
    const double t = sim_t();
    SensorState sensors;
    robot_.Read(t, sensors);  // a simulated robot: its reads cannot fail
    const double r = config_.firmware.geometry.wheel_radius_m;
    ServerSample sample;
    sample.t_s = t;
    sample.true_pose = plant_.GroundTruthPose();
    sample.true_twist = plant_.GroundTruthTwist();
    sample.telemetry = plant_.Telemetry();
    sample.reported_pose = ReportedPose();
    sample.setpoint = firmware_.setpoint();
    sample.commanded = firmware_.velocity();
    sample.wheels = firmware_.Wheels();
    sample.client_open = firmware_.open();
    if (firmware_.open()) {
      Sip sip = firmware_.SipTemplate();
      sip.x_mm = Mm(sample.reported_pose.x_m);
      sip.y_mm = Mm(sample.reported_pose.y_m);
      sip.theta = ToUnits(sample.reported_pose.theta_rad);
      sip.left_mm_s = Mm(sensors.wheel_speeds.left_radps * r);
      sip.right_mm_s = Mm(sensors.wheel_speeds.right_radps * r);
      sip.rot_vel_ddeg_s = static_cast<int>(std::lround(RadToDeg(sample.true_twist.w_radps) * 10));
      sip.moving = sip.left_mm_s != 0 || sip.right_mm_s != 0;
      Send(EncodePacket(BuildSipPayload(sip)));
      ++stats_.sips_sent;
    }
    if (k <= last_cycle) {
      ++stats_.samples;
      if (on_sample) on_sample(sample);
    }
  };
  // the record is at its cap while more of it was due: the serve ends here
  const auto record_full = [&] { return stats_.samples >= config_.max_samples && k < last_cycle; };
  const long end_cycle = last_cycle + std::max(0L, std::lround(config_.linger_s / cycle_s));

  while (stop == nullptr || !stop->load()) {
    // wait for a packet, a connection or the next firmware cycle (at most 20 ms)
    int timeout_ms = 20;
    if (started && !config_.lockstep) {
      const auto due = wall0 + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(sim_t() / config_.speed));
      const auto ms =
          std::chrono::duration_cast<std::chrono::milliseconds>(due - Clock::now()).count();
      timeout_ms = static_cast<int>(std::clamp<long long>(ms, 0, 20));
    }
    pollfd fds[2] = {{listen_fd_, POLLIN, 0}, {client_fd_, POLLIN, 0}};
    poll(fds, client_fd_ >= 0 ? 2 : 1, timeout_ms);
    // the current client first, so one that just left is not taken for a second client
    ReadClient(started ? sim_t() : 0.0);
    Accept();
    CheckTimeouts();
    if (!started && firmware_.open()) {
      started = true;
      wall0 = Clock::now();
      report();
    }
    if (!started) continue;
    if (record_full()) break;
    // one firmware cycle: the ramps, the wheels, the plant; a SIP when one is due
    const auto cycle = [&] {
      firmware_.Update(sim_t() + cycle_s, cycle_s, ReportedPose().theta_rad);
      if (HalStatus st = robot_.Write(sim_t(), firmware_.Wheels()); !st.ok) {
        status = HalStatus::Error("robot write: " + st.message);
        return false;
      }
      for (long j = 0; j < steps_per_cycle; ++j) plant_.Step(config_.physics_dt_s);
      ++k;
      if (k % cycles_per_sip == 0) report();
      return !record_full();
    };
    if (config_.lockstep && !firmware_.open()) {
      // the client has gone: the stopped robot's record runs to its end at once
      while (k < last_cycle && cycle()) {
      }
    } else if (config_.lockstep) {
      // one SIP period for each PULSE the client sent, on no wall clock
      for (; releases_ > 0 && k < end_cycle; --releases_) {
        bool going = true;
        for (long n = 0; n < cycles_per_sip && k < end_cycle && going; ++n) going = cycle();
        if (!going) break;
      }
    } else {
      // catch up with the wall clock, one firmware cycle at a time (at most 1 s of it per pass)
      const double target_s =
          config_.speed * std::chrono::duration<double>(Clock::now() - wall0).count();
      const long max_cycles = std::max(1L, std::lround(1.0 / cycle_s));
      for (long n = 0; n < max_cycles && sim_t() + cycle_s <= target_s + 1e-12 && k < end_cycle;
           ++n) {
        if (!cycle()) break;
      }
    }
    if (!status.ok || k >= end_cycle || (k >= last_cycle && !firmware_.open())) break;
    if (record_full()) break;
  }
  stats_.record_full = record_full();
  robot_.Deactivate();
  DropClient("session ended");
  stats_.firmware = firmware_.stats();
  stats_.wire = receiver_.stats();
  return status;
}

}  // namespace twistbench::arcos
