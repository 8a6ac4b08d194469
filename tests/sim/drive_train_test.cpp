#include "sim/plant/drive_train.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

RobotModel Model() {
  RobotModel m;  // the struct defaults are the bundled model's values
  return m;
}

// at stall with full voltage the driver's current limit caps the torque: G k_t I_max
// (a limit of 2 A, well below the 5.2 A stall current V / R, so the two cannot be confused:
// the bundled model's limit sits at stall), and without the limit the stall torque G k_t V / R
TEST(WheelDriveTest, TorqueSaturatesAtTheCurrentLimit) {
  RobotModel m = Model();
  m.motor_current_limit_a = 2.0;
  WheelDrive drive(m);
  drive.Step(100.0, 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(drive.voltage_v(), 12.0);
  EXPECT_NEAR(drive.motor_torque_nm(), 38.3 * 0.025 * 2.0, 1e-12);
  EXPECT_NEAR(drive.max_torque_nm(), 38.3 * 0.025 * 2.0, 1e-12);
  m.motor_current_limit_a = 100.0;
  WheelDrive stall(m);
  stall.Step(100.0, 0.0, 1e-3);
  EXPECT_NEAR(stall.motor_torque_nm(), 38.3 * 0.025 * 12.0 / 2.3, 1e-12);
}

// the torque at full voltage falls with speed through the back-EMF: G k_t (V - k_t G w) / R
TEST(WheelDriveTest, TorqueFallsWithSpeed) {
  WheelDrive drive(Model());
  double last = INFINITY;
  for (double w : {2.0, 6.0, 10.0, 12.0}) {
    drive.Reset();
    drive.Step(100.0, w, 1e-3);
    const double expected = 38.3 * 0.025 * (12.0 - 0.025 * 38.3 * w) / 2.3;
    EXPECT_NEAR(drive.motor_torque_nm(), std::min(expected, drive.max_torque_nm()), 1e-12);
    EXPECT_LT(drive.motor_torque_nm(), last);
    last = drive.motor_torque_nm();
  }
}

// no-load top speed: where motor torque equals the friction, about 12.2 rad/s (1.19 m/s)
TEST(WheelDriveTest, NoLoadTopSpeedIsNearTheRobotsTopSpeed) {
  WheelDrive drive(Model());
  double w = 0.0;
  const double inertia = 0.01;  // kg m^2: a free wheel with its rotor
  for (int k = 0; k < 20000; ++k) w += drive.Step(100.0, w, 1e-3) * 1e-3 / inertia;
  EXPECT_NEAR(w * 0.0975, 1.19, 0.02);
}

// the PI holds a set-point against a load without steady error (integral action)
TEST(WheelDriveTest, VelocityLoopRemovesSteadyError) {
  WheelDrive drive(Model());
  double w = 0.0;
  const double inertia = 0.05, load_nm = 1.0;
  for (int k = 0; k < 5000; ++k) w += (drive.Step(5.0, w, 1e-3) - load_nm) * 1e-3 / inertia;
  EXPECT_NEAR(w, 5.0, 1e-3);
}

}  // namespace
}  // namespace twistbench
