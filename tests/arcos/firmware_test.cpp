// The robot side of ARCOS without sockets: handshake, ramps, caps, VEL2, watchdog, counters.
#include "sim/arcos/firmware.hpp"

#include <gtest/gtest.h>

#include "sim/arcos/commands.hpp"

namespace twistbench::arcos {
namespace {

// the payload of an encoded packet
Bytes Payload(const Bytes& packet) { return Bytes(packet.begin() + 3, packet.end() - 2); }

Firmware OpenFirmware() {
  Firmware f(FirmwareConfig{});
  for (std::uint8_t c : {kSync0, kSync1, kSync2, kOpen}) f.Handle(Payload(EncodeCommand(c)), 0, 0);
  return f;
}

TEST(FirmwareTest, HandshakeEchoesSyncsAndNamesTheRobot) {
  Firmware f(FirmwareConfig{});
  const auto r0 = f.Handle(Payload(EncodeCommand(kSync0)), 0, 0);
  ASSERT_EQ(r0.size(), 1u);
  EXPECT_EQ(r0[0], EncodeCommand(kSync0));
  EXPECT_EQ(f.Handle(Payload(EncodeCommand(kSync1)), 0, 0)[0], EncodeCommand(kSync1));
  const auto r2 = f.Handle(Payload(EncodeCommand(kSync2)), 0, 0);
  ASSERT_EQ(r2.size(), 1u);
  const Bytes p = Payload(r2[0]);
  const std::string text(p.begin() + 1, p.end());
  EXPECT_EQ(text, std::string("twistbench\0Pioneer\0p3dx-sh\0", 27));
  EXPECT_FALSE(f.open());
  f.Handle(Payload(EncodeCommand(kOpen)), 0, 0);
  EXPECT_TRUE(f.open());
}

TEST(FirmwareTest, OutOfOrderHandshakeIsIgnoredAndCounted) {
  Firmware f(FirmwareConfig{});
  EXPECT_TRUE(f.Handle(Payload(EncodeCommand(kSync2)), 0, 0).empty());
  EXPECT_TRUE(f.Handle(Payload(EncodeIntCommand(kVel, 100)), 0, 0).empty());
  EXPECT_EQ(f.stats().unknown_commands, 2);
  EXPECT_FALSE(f.open());
}

TEST(FirmwareTest, VelRampsAtTransAccelAndIsCappedBySetv) {
  Firmware f = OpenFirmware();
  f.Handle(Payload(EncodeIntCommand(kSetV, 500)), 0, 0);
  f.Handle(Payload(EncodeIntCommand(kVel, 900)), 0, 0);
  // 0.3 m/s^2 default: 0.03 m/s after 0.1 s
  Twist2 v;
  for (int i = 0; i < 10; ++i) v = f.Update(0.01 * (i + 1), 0.01, 0);
  EXPECT_NEAR(v.v_mps, 0.03, 1e-12);
  for (int i = 10; i < 300; ++i) {
    if (i % 100 == 0) f.Handle(Payload(EncodeCommand(kPulse)), 0.01 * i, 0);  // the watchdog
    v = f.Update(0.01 * (i + 1), 0.01, 0);
  }
  EXPECT_NEAR(v.v_mps, 0.5, 1e-12);  // SETV 500 caps the 900 set-point
  // STOP decelerates at the ramp, ESTOP at once
  f.Handle(Payload(EncodeCommand(kStop)), 3.0, 0);
  v = f.Update(3.1, 0.1, 0);
  EXPECT_NEAR(v.v_mps, 0.47, 1e-12);
  f.Handle(Payload(EncodeCommand(kEStop)), 3.1, 0);
  EXPECT_EQ(f.velocity().v_mps, 0.0);
}

TEST(FirmwareTest, RvelAndSetraRampRotation) {
  Firmware f = OpenFirmware();
  f.Handle(Payload(EncodeIntCommand(kSetRa, 50)), 0, 0);
  f.Handle(Payload(EncodeIntCommand(kRVel, -30)), 0, 0);
  const Twist2 v = f.Update(0.1, 0.1, 0);
  EXPECT_NEAR(v.w_radps, -DegToRad(5.0), 1e-12);  // 50 deg/s^2 for 0.1 s
}

TEST(FirmwareTest, Vel2SetsEachWheelInDivisorSteps) {
  Firmware f = OpenFirmware();
  // left -5 (0xFB), right +10 (0x0A): 0xFB0A as a signed int is -1270
  f.Handle(Payload(EncodeIntCommand(kVel2, static_cast<std::int16_t>(0xFB0A))), 0, 0);
  const Twist2 set = f.setpoint();
  const double l = -0.1, r = 0.2;  // times 20 mm/s
  EXPECT_NEAR(set.v_mps, 0.5 * (l + r), 1e-12);
  EXPECT_NEAR(set.w_radps, (r - l) / f.config().geometry.track_m, 1e-12);
}

TEST(FirmwareTest, HeadTurnsTowardTheHeading) {
  Firmware f = OpenFirmware();
  f.Handle(Payload(EncodeIntCommand(kHead, 90)), 0, 0);
  f.Update(0.01, 0.01, 0.0);
  EXPECT_GT(f.setpoint().w_radps, 0.0);
  f.Handle(Payload(EncodeIntCommand(kDHead, -45)), 0, DegToRad(90));
  f.Update(0.02, 0.01, DegToRad(90));
  EXPECT_LT(f.setpoint().w_radps, 0.0);  // the target is 45 deg
}

TEST(FirmwareTest, WatchdogStopsASilentClient) {
  Firmware f = OpenFirmware();
  f.Handle(Payload(EncodeIntCommand(kVel, 200)), 0, 0);
  f.Update(1.9, 0.01, 0);
  EXPECT_EQ(f.setpoint().v_mps, 0.2);
  f.Update(2.01, 0.01, 0);
  EXPECT_EQ(f.setpoint().v_mps, 0.0);
  EXPECT_EQ(f.stats().watchdog_stops, 1);
}

TEST(FirmwareTest, UnknownCommandsAreCountedNotFatal) {
  Firmware f = OpenFirmware();
  f.Handle(Payload(EncodeIntCommand(200, 1)), 0, 0);
  f.Handle(Payload(EncodeStringCommand(kVel, "x")), 0, 0);  // wrong argument type
  EXPECT_EQ(f.stats().unknown_commands, 2);
  EXPECT_TRUE(f.open());
  f.Handle(Payload(EncodeIntCommand(kEnable, 0)), 0, 0);
  f.Handle(Payload(EncodeIntCommand(kVel, 200)), 0, 0);
  EXPECT_EQ(f.Update(1, 1, 0).v_mps, 0.0);  // motors disabled
  EXPECT_EQ(f.SipTemplate().flags & 1, 0);
}

}  // namespace
}  // namespace twistbench::arcos
