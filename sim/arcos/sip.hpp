#pragma once
/// The standard server information packet (SIP, type 0x32 stopped / 0x33 moving): what the
/// robot reports every 100 ms, in ARCOS units. Data after the type byte, little-endian:
/// XPOS u16 (mm, low 15 bits), YPOS u16 (mm, low 15 bits), THPOS s16 (4096 per revolution),
/// L VEL s16 (mm/s), R VEL s16 (mm/s), BATTERY u8 (0.1 V), STALL AND BUMPERS u16 (bit 0 left
/// wheel stalled, bit 8 right), CONTROL s16 (heading set-point, robot angle units), FLAGS u16
/// (bit 0 motors enabled), COMPASS u8, SONAR COUNT u8 (0: no readings follow), GRIP_STATE u8,
/// ANPORT u8, ANALOG u8, DIGIN u8, DIGOUT u8, BATTERYX10 u16 (0.1 V), CHARGESTATE u8,
/// ROTVEL s16 (0.1 deg/s), FAULTFLAGS u16.

#include <cstdint>
#include <optional>
#include <span>

#include "sim/arcos/packet.hpp"

namespace twistbench::arcos {

struct Sip {
  bool moving = false;     ///< type 0x33 (else 0x32)
  int x_mm = 0;            ///< odometry x (only the low 15 bits go on the wire)
  int y_mm = 0;            ///< odometry y (only the low 15 bits go on the wire)
  int theta = 0;           ///< heading, robot angle units in [-2048, 2047]
  int left_mm_s = 0;       ///< left wheel velocity
  int right_mm_s = 0;      ///< right wheel velocity
  int battery_dv = 130;    ///< battery, 0.1 V
  int stall_bumpers = 0;   ///< bit 0 left wheel stalled, bit 8 right wheel stalled
  int control = 0;         ///< heading set-point, robot angle units
  int flags = 0;           ///< bit 0 motors enabled
  int rot_vel_ddeg_s = 0;  ///< rotational velocity, 0.1 deg/s
  int fault_flags = 0;
};

/// The SIP's payload (type byte first), ready for EncodePacket().
Bytes BuildSipPayload(const Sip& sip);

/// Reads a SIP payload; nullopt when it is not a standard SIP or ends before ROTVEL. Fields
/// after SONAR COUNT are read past the sonar readings. x_mm and y_mm come back in [0, 32767].
std::optional<Sip> ParseSipPayload(std::span<const std::uint8_t> payload);

/// The signed change from `previous` to `current` of a 15-bit wrapping position, mm.
int Wrap15Delta(int previous, int current);

}  // namespace twistbench::arcos
