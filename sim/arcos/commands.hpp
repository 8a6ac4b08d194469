#pragma once
/// ARCOS command numbers (client to robot) and server packet types, as ARIA's ArCommands.h
/// numbers them. SYNC0/1/2 share their numbers with PULSE/OPEN/CLOSE: which one a packet is
/// depends on whether the connection is open yet.

#include <cstdint>

namespace twistbench::arcos {

enum CommandNumber : std::uint8_t {
  kSync0 = 0,
  kSync1 = 1,
  kSync2 = 2,
  kPulse = 0,   ///< keep-alive (resets the watchdog)
  kOpen = 1,    ///< start the servers: SIPs begin
  kClose = 2,   ///< stop the servers and the robot
  kEnable = 4,  ///< int: 1 enables the motors, 0 disables them
  kSetA = 5,    ///< int mm/s^2: > 0 translational acceleration, < 0 deceleration
  kSetV = 6,    ///< int mm/s: translational velocity cap
  kSetO = 7,    ///< reset the odometry origin to the current pose
  kSetRv = 10,  ///< int deg/s: rotational velocity cap
  kVel = 11,    ///< int mm/s: translational velocity set-point
  kHead = 12,   ///< int deg: absolute heading set-point
  kDHead = 13,  ///< int deg: heading set-point relative to the current heading
  kRVel = 21,   ///< int deg/s: rotational velocity set-point
  kSetRa = 23,  ///< int deg/s^2: > 0 rotational acceleration, < 0 deceleration
  kStop = 29,   ///< stop at the deceleration limits, motors stay enabled
  kVel2 = 32,   ///< int: high byte left, low byte right wheel, signed, times Vel2Divisor mm/s
  kEStop = 55,  ///< stop at once, ignoring the ramps
};

/// Standard SIP packet types (robot to client).
inline constexpr std::uint8_t kSipStopped = 0x32;
inline constexpr std::uint8_t kSipMoving = 0x33;

/// Robot angle units: 4096 per revolution.
inline constexpr double kAngleUnitsPerRev = 4096.0;

}  // namespace twistbench::arcos
