#pragma once
/// The robot side of ARCOS without the transport: the handshake state, the motion commands,
/// the watchdog and the SIP contents; the ramps and caps are MotionFirmware's
/// (sim/firmware/), the same as in front of every simulated backend.
/// Pure and time-driven (the caller passes the simulation time), so it is tested without
/// sockets. Units inside are SI; ARCOS units only at the packet boundary.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "controller/types.hpp"
#include "sim/arcos/packet.hpp"
#include "sim/arcos/sip.hpp"
#include "sim/firmware/motion_firmware.hpp"

namespace twistbench::arcos {

struct FirmwareConfig {
  DriveGeometry geometry;  ///< converts (v, w) to wheel speeds and VEL2 to (v, w)
  /// TransAccel/TransDecel/RotAccel/RotDecel, TransVelMax/RotVelMax at the start of a
  /// session (SETA, SETRA, SETV, SETRV change them for the session)
  FirmwareLimits limits;
  double abs_trans_vel_max_mps = 2.2;     ///< no SETV goes above (ARIA's absolute cap)
  double abs_rot_vel_max_radps = 8.727;   ///< no SETRV goes above (500 deg/s)
  double heading_gain_per_s = 3.0;        ///< HEAD/DHEAD: w set-point per rad of heading error
  double watchdog_s = 2.0;                ///< no command for this long stops the robot
  int vel2_divisor_mm_s = 20;             ///< VEL2 byte units
  std::string robot_name = "twistbench";  ///< SYNC2 reply
  std::string robot_class = "Pioneer";
  std::string robot_subclass = "p3dx-sh";
};

/// Counters a session reports.
struct FirmwareStats {
  long commands = 0;          ///< commands handled (handshake included)
  long unknown_commands = 0;  ///< ignored: unknown number, bad argument or out of sequence
  long watchdog_stops = 0;    ///< times the watchdog stopped the robot
};

class Firmware {
 public:
  enum class Phase { kSync0, kSync1, kSync2, kReady, kOpen };

  explicit Firmware(FirmwareConfig config);

  /// Handles one received payload at time t_s; `heading_rad` is the current reported heading
  /// (for DHEAD). Returns the packets to send back (the handshake echoes), possibly none.
  std::vector<Bytes> Handle(std::span<const std::uint8_t> payload, double t_s, double heading_rad);

  /// Advances the ramps by dt_s at time t_s (after dt_s has passed) and applies the watchdog;
  /// returns the body velocity the motors are driven at.
  Twist2 Update(double t_s, double dt_s, double heading_rad);

  /// The wheel speeds of the current (ramped) velocity; zero with the motors disabled.
  WheelSpeeds Wheels() const;

  /// Stops at once and forgets the session (disconnect, CLOSE).
  void Disconnect();

  /// SIP fields that come from the firmware (flags, control); the pose and velocities are
  /// filled by the caller.
  Sip SipTemplate() const;

  Phase phase() const { return phase_; }
  bool open() const { return phase_ == Phase::kOpen; }
  bool motors_enabled() const { return motors_enabled_; }
  Twist2 setpoint() const { return motion_.setpoint(); }
  Twist2 velocity() const { return motion_.velocity(); }
  const FirmwareLimits& limits() const { return motion_.limits(); }
  const FirmwareStats& stats() const { return stats_; }
  const FirmwareConfig& config() const { return config_; }
  /// true once SETO was received since the last call
  bool TakeOdometryReset();

 private:
  void Stop(bool at_once);

  FirmwareConfig config_;
  Phase phase_ = Phase::kSync0;
  bool motors_enabled_ = true;  // MobileSim starts with the motors enabled
  bool heading_mode_ = false;
  double heading_target_rad_ = 0.0;
  MotionFirmware motion_;  // set-points, caps and ramps
  double last_command_s_ = 0.0;
  bool odometry_reset_ = false;
  FirmwareStats stats_;
};

}  // namespace twistbench::arcos
