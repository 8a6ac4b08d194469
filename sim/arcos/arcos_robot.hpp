#pragma once
/// The `arcos` HAL backend: the client side of ARCOS over TCP (MobileSim, `twistbench serve`,
/// or a Pioneer behind a serial-to-TCP bridge). Configure() connects and does the handshake
/// (SYNC0/1/2, OPEN, ENABLE), Activate() waits for the first SIP, Write() sends the wheel
/// speeds as VEL + RVEL (or VEL2), Read() drains the socket and returns the latest SIP's pose
/// and wheel speeds, Deactivate() sends STOP and CLOSE. No threads: the socket is read at Read().

#include <chrono>
#include <optional>
#include <string>

#include "sim/arcos/packet.hpp"
#include "sim/arcos/sip.hpp"
#include "sim/hal/robot_hardware.hpp"
#include "sim/scenario/firmware_limits.hpp"

namespace twistbench::arcos {

/// How wheel speeds go on the wire.
enum class DriveCommand {
  kVelRvel,  ///< VEL (1 mm/s) and RVEL (1 deg/s)
  kVel2,     ///< VEL2, each wheel in Vel2Divisor (20 mm/s) steps
};

struct ArcosRobotConfig {
  std::string host = "127.0.0.1";  ///< name or address of the robot (or simulator)
  int port = 8101;                 ///< TCP port
  std::string device;              ///< a serial port (e.g. /dev/ttyUSB0): used instead of TCP
  int baud = 9600;                 ///< serial speed: 9600, 19200, 38400, 57600 or 115200
  double timeout_s = 2.0;          ///< no answer (handshake reply, SIP) for this long: error
  DriveCommand command = DriveCommand::kVelRvel;
  int vel2_divisor_mm_s = 20;  ///< VEL2 byte units
  DriveGeometry geometry;      ///< wheel radius (wheel speeds) and track (VEL+RVEL)
  Pose2 initial_pose;          ///< the robot's pose at the first SIP (odometry is relative)
  /// sent after OPEN as SETA/SETA-/SETRA/SETRA-/SETV/SETRV (mm/s^2, deg/s^2, mm/s, deg/s);
  /// none: the robot keeps the limits in its flash
  std::optional<FirmwareLimits> firmware_limits;
  /// the robot's clock in times real time (`robot.arcos.speed`): the runner paces periods to it
  double speed = 1.0;
  /// against `twistbench serve --lockstep` (`robot.arcos.clock: lockstep`): no pacing; Read(t)
  /// waits for the SIP of time t, sending a PULSE for each SIP period the served robot is to
  /// advance (after the command of the period before)
  bool lockstep = false;
  double sip_period_s = 0.1;  ///< the robot's SIP period, what lockstep counts SIPs by
};

class ArcosRobot final : public RobotHardware {
 public:
  explicit ArcosRobot(ArcosRobotConfig config) : config_(std::move(config)) {}
  ~ArcosRobot() override;

  double WallClockSpeed() const override { return config_.lockstep ? 0.0 : config_.speed; }

  /// The SYNC2 reply's robot name, class and subclass (after Configure()).
  const std::string& robot_name() const { return name_; }
  const std::string& robot_class() const { return class_; }
  const std::string& robot_subclass() const { return subclass_; }
  long sips_received() const { return sips_; }
  const ReceiverStats& wire_stats() const { return receiver_.stats(); }

 protected:
  HalStatus DoConfigure() override;
  HalStatus DoActivate() override;
  HalStatus DoDeactivate() override;
  HalStatus DoRead(double t_s, SensorState& out) override;
  HalStatus DoWrite(double t_s, const WheelSpeeds& command) override;

 private:
  using Clock = std::chrono::steady_clock;
  std::string Where() const;
  HalStatus Send(const Bytes& bytes);
  // reads what is there (waiting up to wait_s for something); false on a closed socket
  bool Pump(double wait_s);
  void TakeSip(const Sip& sip);
  // sends `command` until a packet with that first byte arrives (or the timeout)
  HalStatus Exchange(std::uint8_t command, Bytes& reply);
  void CloseSocket();
  HalStatus OpenSerial();  // the serial port instead of TCP
  HalStatus Handshake();   // SYNC0-2, OPEN, ENABLE, the first SIP
  bool serial_ = false;

  ArcosRobotConfig config_;
  int fd_ = -1;
  PacketReceiver receiver_;
  std::string name_, class_, subclass_;
  long sips_ = 0;
  bool has_sip_ = false;
  Sip first_, last_;
  double x_mm_ = 0.0, y_mm_ = 0.0;  // unwrapped odometry
  Clock::time_point last_sip_time_;
  Bytes pending_reply_;  // a non-SIP packet read while pumping
  bool has_pending_reply_ = false;
};

}  // namespace twistbench::arcos
