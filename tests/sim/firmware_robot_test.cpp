// The motion firmware (sim/firmware/): ramps, caps and VEL2 recomposition checked against their
// definitions, then in front of the kinematic and Bullet robots, from rest and from motion.
#include "sim/firmware/firmware_robot.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "common/pioneer_model.hpp"
#include "sim/bullet/bullet_robot.hpp"
#include "sim/kinematic/kinematic_robot.hpp"
#include "sim/loader/scenario_loader.hpp"

namespace twistbench {
namespace {

using testing::Measured;
using testing::PioneerModel;

const DriveGeometry kGeometry{0.0975, 0.33};

FirmwareLimits Limits() {
  FirmwareLimits l;
  l.trans_accel_mps2 = 0.3;
  l.trans_decel_mps2 = 0.6;
  l.rot_accel_radps2 = 1.0;
  l.rot_decel_radps2 = 2.0;
  l.trans_vel_max_mps = 0.8;
  l.rot_vel_max_radps = 1.5;
  l.cycle_s = 0.005;
  return l;
}

TEST(MotionFirmwareTest, RampsAtTheAccelerationThenHoldsTheSetpoint) {
  MotionFirmware f(Limits(), kGeometry);
  f.SetTwist({0.5, -1.2});
  // 0.3 m/s^2 and 1 rad/s^2 for 1 s: 200 cycles of 5 ms, each exactly a * dt
  Twist2 v;
  for (int i = 0; i < 200; ++i) v = f.Update(0.005);
  EXPECT_NEAR(v.v_mps, 0.3, 1e-12);
  EXPECT_NEAR(v.w_radps, -1.0, 1e-12);
  for (int i = 0; i < 200; ++i) v = f.Update(0.005);
  EXPECT_EQ(v.v_mps, 0.5);
  EXPECT_EQ(v.w_radps, -1.2);
}

TEST(MotionFirmwareTest, DeceleratesAtTheDecelerationAndThroughZero) {
  MotionFirmware f(Limits(), kGeometry);
  f.SetTwist({0.6, 1.0});
  for (int i = 0; i < 1000; ++i) f.Update(0.005);
  ASSERT_EQ(f.velocity().v_mps, 0.6);
  // reversing: |v| shrinks at the deceleration (0.6 m/s^2) all the way through zero
  f.SetTwist({-0.6, -1.0});
  for (int i = 0; i < 100; ++i) f.Update(0.005);
  EXPECT_NEAR(f.velocity().v_mps, 0.3, 1e-12);
  EXPECT_NEAR(f.velocity().w_radps, 0.0, 1e-12);  // 2 rad/s^2 for 0.5 s
  for (int i = 0; i < 100; ++i) f.Update(0.005);
  EXPECT_NEAR(f.velocity().v_mps, 0.0, 1e-12);
  // STOP at the decelerations, E-STOP at once
  f.Stop(false);
  f.SetTwist({0.4, 0});
  for (int i = 0; i < 1000; ++i) f.Update(0.005);
  f.Stop(false);
  f.Update(0.1);
  EXPECT_NEAR(f.velocity().v_mps, 0.34, 1e-12);
  f.Stop(true);
  EXPECT_EQ(f.velocity().v_mps, 0.0);
}

TEST(MotionFirmwareTest, CapsTranslationAndRotationSeparately) {
  MotionFirmware f(Limits(), kGeometry);
  f.SetTwist({2.0, -4.0});
  for (int i = 0; i < 2000; ++i) f.Update(0.005);
  EXPECT_EQ(f.velocity().v_mps, 0.8);
  EXPECT_EQ(f.velocity().w_radps, -1.5);
}

// VEL2 (independent wheels) is recomposed into translation and rotation (ARCOS manual), so a
// wheel-speed step ramps the body's v and w, not each wheel at its own rate
TEST(MotionFirmwareTest, Vel2IsRecomposedIntoTranslationAndRotation) {
  MotionFirmware f(Limits(), kGeometry);
  const Twist2 target{0.2, 0.5};
  f.SetWheels(WheelSpeedsFromTwist(target, kGeometry));
  EXPECT_NEAR(f.setpoint().v_mps, 0.2, 1e-15);
  EXPECT_NEAR(f.setpoint().w_radps, 0.5, 1e-15);
  f.Update(0.1);
  const Twist2 ramped{0.03, 0.1};
  const WheelSpeeds w = f.Wheels();
  const WheelSpeeds expected = WheelSpeedsFromTwist(ramped, kGeometry);
  EXPECT_NEAR(w.right_radps, expected.right_radps, 1e-12);
  EXPECT_NEAR(w.left_radps, expected.left_radps, 1e-12);
}

// the kinematic robot behind the firmware is MobileSim-like: the distance after a 0.4 m/s step
// command is that of the ramp, 1/2 a t^2 for t <= v / a, exactly (to the 5 ms cycle's
// staircase: the speed leads the continuous ramp by half a step, a dt / 2)
TEST(FirmwareRobotTest, KinematicRobotFollowsTheRampExactly) {
  KinematicRobot inner(kGeometry, Pose2{});
  FirmwareLimits l = Limits();
  FirmwareRobot robot(inner, inner, l, kGeometry, 1e-3);
  ASSERT_TRUE(robot.Configure().ok);
  ASSERT_TRUE(robot.Activate().ok);
  EXPECT_EQ(robot.steps_per_cycle(), 5);
  ASSERT_TRUE(robot.Write(0.0, WheelSpeedsFromTwist({0.4, 0.0}, kGeometry)).ok);
  for (int k = 0; k < 1000; ++k) robot.Step(1e-3);
  // after 1 s: v = 0.3 m/s; x = sum over 200 cycles of (i+1) a dt * dt = a dt^2 200 201 / 2
  EXPECT_NEAR(robot.GroundTruthTwist().v_mps, 0.3, 1e-12);
  const double dt = 0.005;
  EXPECT_NEAR(robot.GroundTruthPose().x_m, 0.3 * dt * dt * 200 * 201 / 2, 1e-12);
  // from motion: a zero command brakes at TransDecel (0.6 m/s^2): 0.5 s to a stop
  for (int k = 0; k < 1000; ++k) robot.Step(1e-3);
  ASSERT_NEAR(robot.GroundTruthTwist().v_mps, 0.4, 1e-12);
  ASSERT_TRUE(robot.Write(2.0, {}).ok);
  for (int k = 0; k < 250; ++k) robot.Step(1e-3);
  EXPECT_NEAR(robot.GroundTruthTwist().v_mps, 0.25, 1e-12);
  for (int k = 0; k < 500; ++k) robot.Step(1e-3);
  EXPECT_EQ(robot.GroundTruthTwist().v_mps, 0.0);
  EXPECT_FALSE(robot.Write(3.0, {NAN, 0.0}).ok);
}

// on the Bullet robot a 0.6 m/s step takes v / a = 2 s at the model's 0.3 m/s^2: half of it
// after 1 s, within the velocity loop's lag (~50 ms: 0.3 m/s^2 x 0.05 s = 0.015 m/s); without
// the firmware the wheels spin up in a fraction of a second
TEST(FirmwareRobotTest, BulletRobotAccelerationIsTheFirmwaresRamp) {
  BulletRobotConfig config;
  config.model = PioneerModel();
  config.physics_rate_hz = 1000.0;  // stepped at 1 ms below
  BulletRobot inner(config);
  FirmwareRobot robot(inner, inner, config.model.firmware, config.model.geometry, 1e-3);
  ASSERT_TRUE(robot.Configure().ok);
  ASSERT_TRUE(robot.Activate().ok);
  robot.Write(0.0, WheelSpeedsFromTwist({0.6, 0.0}, config.model.geometry));
  for (int k = 0; k < 1000; ++k) robot.Step(1e-3);
  Measured("speed after 1 s of ramp, m/s", robot.GroundTruthTwist().v_mps);
  EXPECT_NEAR(robot.GroundTruthTwist().v_mps, 0.3, 0.02);
  for (int k = 0; k < 1500; ++k) robot.Step(1e-3);
  EXPECT_NEAR(robot.GroundTruthTwist().v_mps, 0.6, 0.01);
  // from motion: braking at TransDecel 0.3 m/s^2, 0.3 m/s left after 1 s
  robot.Write(2.5, {});
  for (int k = 0; k < 1000; ++k) robot.Step(1e-3);
  Measured("speed after 1 s of braking, m/s", robot.GroundTruthTwist().v_mps);
  EXPECT_NEAR(robot.GroundTruthTwist().v_mps, 0.3, 0.02);

  BulletRobot bare(config);
  bare.Configure();
  bare.Activate();
  bare.Write(0.0, WheelSpeedsFromTwist({0.6, 0.0}, config.model.geometry));
  for (int k = 0; k < 1000; ++k) bare.Step(1e-3);
  EXPECT_NEAR(bare.GroundTruthTwist().v_mps, 0.6, 0.01);
}

}  // namespace
}  // namespace twistbench
