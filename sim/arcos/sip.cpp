#include "sim/arcos/sip.hpp"

#include "sim/arcos/commands.hpp"

namespace twistbench::arcos {

Bytes BuildSipPayload(const Sip& sip) {
  Bytes out;
  out.reserve(40);
  PutU8(out, sip.moving ? kSipMoving : kSipStopped);
  PutU16(out, sip.x_mm & 0x7FFF);
  PutU16(out, sip.y_mm & 0x7FFF);
  PutU16(out, sip.theta);
  PutU16(out, sip.left_mm_s);
  PutU16(out, sip.right_mm_s);
  PutU8(out, sip.battery_dv);
  PutU16(out, sip.stall_bumpers);
  PutU16(out, sip.control);
  PutU16(out, sip.flags);
  PutU8(out, 0);                // compass
  PutU8(out, 0);                // sonar count: no readings
  PutU8(out, 0);                // grip state
  PutU8(out, 0);                // analog port selected
  PutU8(out, 0);                // analog
  PutU8(out, 0);                // digital in
  PutU8(out, 0);                // digital out
  PutU16(out, sip.battery_dv);  // battery x10
  PutU8(out, 0);                // charge state: not charging
  PutU16(out, sip.rot_vel_ddeg_s);
  PutU16(out, sip.fault_flags);
  return out;
}

std::optional<Sip> ParseSipPayload(std::span<const std::uint8_t> payload) {
  if (payload.empty() || (payload[0] != kSipStopped && payload[0] != kSipMoving)) {
    return std::nullopt;
  }
  Sip sip;
  sip.moving = payload[0] == kSipMoving;
  DataReader r(payload.subspan(1));
  const auto x = r.U16(), y = r.U16(), th = r.S16(), lv = r.S16(), rv = r.S16();
  const auto battery = r.U8(), stall = r.U16(), control = r.S16(), flags = r.U16();
  const auto compass = r.U8(), sonars = r.U8();
  if (!sonars) return std::nullopt;
  // each sonar reading: number u8, range u16
  for (int i = 0; i < *sonars; ++i) {
    if (!r.U8() || !r.U16()) return std::nullopt;
  }
  for (int i = 0; i < 5; ++i) {
    if (!r.U8()) return std::nullopt;  // grip, anport, analog, digin, digout
  }
  const auto battery_x10 = r.U16(), charge = r.U8(), rot_vel = r.S16();
  if (!x || !y || !th || !lv || !rv || !battery || !stall || !control || !flags || !compass ||
      !battery_x10 || !charge || !rot_vel) {
    return std::nullopt;
  }
  sip.x_mm = *x & 0x7FFF;
  sip.y_mm = *y & 0x7FFF;
  sip.theta = *th;
  sip.left_mm_s = *lv;
  sip.right_mm_s = *rv;
  sip.battery_dv = *battery_x10 > 0 ? *battery_x10 : *battery;
  sip.stall_bumpers = *stall;
  sip.control = *control;
  sip.flags = *flags;
  sip.rot_vel_ddeg_s = *rot_vel;
  if (const auto faults = r.U16()) sip.fault_flags = *faults;
  return sip;
}

int Wrap15Delta(int previous, int current) {
  int d = (current - previous) & 0x7FFF;
  if (d >= 0x4000) d -= 0x8000;
  return d;
}

}  // namespace twistbench::arcos
