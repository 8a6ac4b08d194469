#include "sim/arcos/arcos_robot.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "sim/arcos/commands.hpp"

namespace twistbench::arcos {

namespace {

int MsOf(double s) { return static_cast<int>(std::clamp(s * 1000.0, 0.0, 60000.0)); }

// "0.5 s", "2 s", "2.13 s"
std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g s", s);
  return text;
}

}  // namespace

ArcosRobot::~ArcosRobot() {
  if (fd_ >= 0) {
    Send(EncodeCommand(kStop));
    Send(EncodeCommand(kClose));
  }
  CloseSocket();
}

std::string ArcosRobot::Where() const {
  return config_.device.empty() ? config_.host + ":" + std::to_string(config_.port)
                                : config_.device;
}

namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
  }
  return B0;
}

}  // namespace

HalStatus ArcosRobot::OpenSerial() {
  // raw 8N1 at the configured speed, no modem control, non-blocking like the socket
  const speed_t speed = BaudConstant(config_.baud);
  if (speed == B0) {
    return HalStatus::Error("unsupported baud rate " + std::to_string(config_.baud) + " for " +
                            Where());
  }
  fd_ = ::open(config_.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) return HalStatus::Error("cannot open " + Where() + ": " + std::strerror(errno));
  termios tio{};
  if (tcgetattr(fd_, &tio) != 0) {
    const std::string why = std::strerror(errno);
    CloseSocket();
    return HalStatus::Error(Where() + " is not a serial port: " + why);
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  cfsetispeed(&tio, speed);
  cfsetospeed(&tio, speed);
  if (tcsetattr(fd_, TCSANOW, &tio) != 0) {
    const std::string why = std::strerror(errno);
    CloseSocket();
    return HalStatus::Error("cannot set up " + Where() + ": " + why);
  }
  tcflush(fd_, TCIOFLUSH);
  serial_ = true;
  return HalStatus::Ok();
}

void ArcosRobot::CloseSocket() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
}

HalStatus ArcosRobot::Send(const Bytes& bytes) {
  if (fd_ < 0) return HalStatus::Error("not connected to " + Where());
  const ssize_t n = serial_ ? ::write(fd_, bytes.data(), bytes.size())
                            : send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  if (n != static_cast<ssize_t>(bytes.size())) {
    return HalStatus::Error("cannot send to " + Where() + ": " +
                            (n < 0 ? std::strerror(errno) : "short write"));
  }
  return HalStatus::Ok();
}

void ArcosRobot::TakeSip(const Sip& sip) {
  if (!has_sip_) {
    first_ = sip;
    x_mm_ = sip.x_mm;
    y_mm_ = sip.y_mm;
  } else {
    x_mm_ += Wrap15Delta(last_.x_mm, sip.x_mm);
    y_mm_ += Wrap15Delta(last_.y_mm, sip.y_mm);
  }
  has_sip_ = true;
  last_ = sip;
  ++sips_;
  last_sip_time_ = Clock::now();
}

bool ArcosRobot::Pump(double wait_s) {
  if (fd_ < 0) return false;
  pollfd p{fd_, POLLIN, 0};
  if (poll(&p, 1, MsOf(wait_s)) <= 0) return true;
  std::uint8_t chunk[4096];
  // bounded: at most 64 chunks, the rest at the next call
  for (int i = 0; i < 64; ++i) {
    const ssize_t n =
        serial_ ? ::read(fd_, chunk, sizeof(chunk)) : recv(fd_, chunk, sizeof(chunk), MSG_DONTWAIT);
    if (n == 0) return false;
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      return false;
    }
    receiver_.Feed(std::span<const std::uint8_t>(chunk, static_cast<std::size_t>(n)));
  }
  while (auto payload = receiver_.Next()) {
    if (auto sip = ParseSipPayload(*payload)) {
      TakeSip(*sip);
    } else {
      pending_reply_ = std::move(*payload);
      has_pending_reply_ = true;
    }
  }
  return true;
}

HalStatus ArcosRobot::Exchange(std::uint8_t command, Bytes& reply) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(config_.timeout_s));
  // resend every 0.3 s, as ARIA does, until the echo arrives
  while (Clock::now() < deadline) {
    if (HalStatus st = Send(EncodeCommand(command)); !st.ok) return st;
    const auto resend = std::min(deadline, Clock::now() + std::chrono::milliseconds(300));
    while (Clock::now() < resend) {
      if (!Pump(std::chrono::duration<double>(resend - Clock::now()).count())) {
        return HalStatus::Error(Where() + " closed the connection during the handshake");
      }
      if (has_pending_reply_) {
        has_pending_reply_ = false;
        if (!pending_reply_.empty() && pending_reply_[0] == command) {
          reply = pending_reply_;
          return HalStatus::Ok();
        }
      }
    }
  }
  return HalStatus::Error("no answer from " + Where() + " to SYNC" + std::to_string(command) +
                          " within " + Seconds(config_.timeout_s));
}

HalStatus ArcosRobot::DoConfigure() {
  if (!config_.device.empty()) {
    if (HalStatus st = OpenSerial(); !st.ok) return st;
    return Handshake();
  }
  // resolve and connect, with the timeout
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(config_.port);
  if (const int rc = getaddrinfo(config_.host.c_str(), port.c_str(), &hints, &found); rc != 0) {
    return HalStatus::Error("cannot resolve " + Where() + ": " + gai_strerror(rc));
  }
  fd_ = socket(AF_INET, SOCK_STREAM, 0);
  fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL, 0) | O_NONBLOCK);
  const int rc = connect(fd_, found->ai_addr, found->ai_addrlen);
  freeaddrinfo(found);
  if (rc != 0 && errno != EINPROGRESS) {
    const std::string why = std::strerror(errno);
    CloseSocket();
    return HalStatus::Error("cannot connect to " + Where() + ": " + why);
  }
  pollfd p{fd_, POLLOUT, 0};
  int err = 0;
  socklen_t len = sizeof(err);
  if (poll(&p, 1, MsOf(config_.timeout_s)) <= 0) {
    CloseSocket();
    return HalStatus::Error("cannot connect to " + Where() + ": no answer within " +
                            Seconds(config_.timeout_s));
  }
  getsockopt(fd_, SOL_SOCKET, SO_ERROR, &err, &len);
  if (err != 0) {
    CloseSocket();
    return HalStatus::Error("cannot connect to " + Where() + ": " + std::strerror(err));
  }
  const int one = 1;
  setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
  return Handshake();
}

HalStatus ArcosRobot::Handshake() {
  // SYNC0, SYNC1, SYNC2 (its reply names the robot), then OPEN and ENABLE
  Bytes reply;
  for (std::uint8_t sync : {kSync0, kSync1, kSync2}) {
    if (HalStatus st = Exchange(sync, reply); !st.ok) {
      CloseSocket();
      return st;
    }
  }
  std::string* fields[] = {&name_, &class_, &subclass_};
  std::size_t field = 0;
  for (std::size_t i = 1; i < reply.size() && field < 3; ++i) {
    if (reply[i] == 0) {
      ++field;
    } else {
      fields[field]->push_back(static_cast<char>(reply[i]));
    }
  }
  if (HalStatus st = Send(EncodeCommand(kOpen)); !st.ok) return st;
  if (config_.firmware_limits) {
    // the scenario's firmware limits, in ARCOS units (SETA/SETRA < 0: the decelerations)
    const FirmwareLimits& l = *config_.firmware_limits;
    const auto mm = [](double si) { return static_cast<int>(std::lround(si * 1000.0)); };
    const auto deg = [](double rad) { return static_cast<int>(std::lround(RadToDeg(rad))); };
    const std::pair<std::uint8_t, int> settings[] = {
        {kSetA, mm(l.trans_accel_mps2)},   {kSetA, -mm(l.trans_decel_mps2)},
        {kSetRa, deg(l.rot_accel_radps2)}, {kSetRa, -deg(l.rot_decel_radps2)},
        {kSetV, mm(l.trans_vel_max_mps)},  {kSetRv, deg(l.rot_vel_max_radps)}};
    for (const auto& [command, value] : settings) {
      if (HalStatus st = Send(EncodeIntCommand(command, value)); !st.ok) return st;
    }
  }
  return Send(EncodeIntCommand(kEnable, 1));
}

HalStatus ArcosRobot::DoActivate() {
  // the first SIP, within the timeout
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(config_.timeout_s));
  while (!has_sip_ && Clock::now() < deadline) {
    if (!Pump(std::chrono::duration<double>(deadline - Clock::now()).count())) {
      return HalStatus::Error(Where() + " closed the connection before its first SIP");
    }
  }
  if (!has_sip_) {
    return HalStatus::Error("no SIP from " + Where() + " within " + Seconds(config_.timeout_s) +
                            " of OPEN");
  }
  return HalStatus::Ok();
}

HalStatus ArcosRobot::DoDeactivate() {
  if (fd_ < 0) return HalStatus::Ok();
  Send(EncodeCommand(kStop));
  const HalStatus st = Send(EncodeCommand(kClose));
  CloseSocket();
  return st;
}

HalStatus ArcosRobot::DoRead(double t_s, SensorState& s) {
  Pump(0.0);
  // in lockstep the served robot waits: one PULSE for each SIP period up to t's SIP, each
  // answered by the next SIP (the first SIP is t = 0's)
  if (config_.lockstep && has_sip_) {
    const long wanted = std::lround(t_s / config_.sip_period_s);
    while (fd_ >= 0 && sips_ - 1 < wanted) {
      const long before = sips_;
      if (HalStatus st = Send(EncodeCommand(kPulse)); !st.ok) return st;
      const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(config_.timeout_s));
      while (fd_ >= 0 && sips_ == before && Clock::now() < deadline) {
        if (!Pump(std::chrono::duration<double>(deadline - Clock::now()).count())) CloseSocket();
      }
      if (sips_ == before) break;  // the check below says why
    }
  }
  s.t_s = t_s;
  // a dead link shows here, not only at the next write
  const double since = std::chrono::duration<double>(Clock::now() - last_sip_time_).count();
  if (fd_ < 0 || since > config_.timeout_s) {
    return HalStatus::Error("no SIP from " + Where() + " for " + Seconds(since) + " (timeout " +
                            Seconds(config_.timeout_s) + ")");
  }
  if (!has_sip_) return HalStatus::Ok();
  const double r = config_.geometry.wheel_radius_m;
  s.wheel_speeds = {last_.right_mm_s * 1e-3 / r, last_.left_mm_s * 1e-3 / r};
  // the pose relative to the first SIP, composed onto the known initial pose
  const double units = 2.0 * std::numbers::pi / kAngleUnitsPerRev;
  const double th0 = first_.theta * units;
  const double dx = (x_mm_ - first_.x_mm) * 1e-3, dy = (y_mm_ - first_.y_mm) * 1e-3;
  const double c0 = std::cos(th0), s0 = std::sin(th0);
  const double lx = c0 * dx + s0 * dy, ly = -s0 * dx + c0 * dy;  // in the first SIP's frame
  const Pose2& p0 = config_.initial_pose;
  const double c = std::cos(p0.theta_rad), sn = std::sin(p0.theta_rad);
  s.has_reported_pose = true;
  s.reported_pose = {p0.x_m + c * lx - sn * ly, p0.y_m + sn * lx + c * ly,
                     WrapAngle(p0.theta_rad + (last_.theta - first_.theta) * units)};
  s.gyro_z_radps = DegToRad(last_.rot_vel_ddeg_s * 0.1);
  return HalStatus::Ok();
}

HalStatus ArcosRobot::DoWrite(double /*t_s*/, const WheelSpeeds& command) {
  Pump(0.0);
  const double since = std::chrono::duration<double>(Clock::now() - last_sip_time_).count();
  if (fd_ < 0 || since > config_.timeout_s) {
    return HalStatus::Error("no SIP from " + Where() + " for " + Seconds(since) + " (timeout " +
                            Seconds(config_.timeout_s) + ")");
  }
  const double r = config_.geometry.wheel_radius_m;
  if (config_.command == DriveCommand::kVel2) {
    const auto byte = [&](double w) {
      const double units = w * r * 1000.0 / config_.vel2_divisor_mm_s;
      return static_cast<int>(std::clamp(std::lround(units), -127L, 127L)) & 0xFF;
    };
    const int raw = (byte(command.left_radps) << 8) | byte(command.right_radps);
    return Send(EncodeIntCommand(kVel2, static_cast<std::int16_t>(raw)));
  }
  const Twist2 twist = TwistFromWheelSpeeds(command, config_.geometry);
  if (HalStatus st =
          Send(EncodeIntCommand(kVel, static_cast<int>(std::lround(twist.v_mps * 1000))));
      !st.ok) {
    return st;
  }
  return Send(EncodeIntCommand(kRVel, static_cast<int>(std::lround(RadToDeg(twist.w_radps)))));
}

}  // namespace twistbench::arcos
