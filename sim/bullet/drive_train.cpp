#include "sim/bullet/drive_train.hpp"

#include <algorithm>
#include <cmath>

namespace twistbench {

namespace {
// speed over which Coulomb friction builds up, rad/s: a smooth sign keeps standstill quiet
constexpr double kCoulombSpeedRadps = 0.05;
}  // namespace

WheelDrive::WheelDrive(const RobotModel& m)
    : gear_ratio_(m.gear_ratio),
      battery_v_(m.battery_voltage_v),
      kt_(m.motor_torque_constant_nm_per_a),
      resistance_ohm_(m.motor_resistance_ohm),
      current_limit_a_(m.motor_current_limit_a),
      viscous_(m.drive_viscous_friction_nm_per_radps),
      coulomb_(m.drive_coulomb_friction_nm),
      kp_(m.velocity_loop_kp_v_per_radps),
      ki_(m.velocity_loop_ki_v_per_rad) {}

double WheelDrive::max_torque_nm() const { return gear_ratio_ * kt_ * current_limit_a_; }

double WheelDrive::Step(double setpoint_radps, double wheel_speed_radps, double dt_s) {
  // PI on the wheel speed, clamped to the battery; the integral stops while clamped
  const double error = setpoint_radps - wheel_speed_radps;
  const double unclamped = kp_ * error + ki_ * (integral_ + error * dt_s);
  voltage_v_ = std::clamp(unclamped, -battery_v_, battery_v_);
  if (voltage_v_ == unclamped) integral_ += error * dt_s;

  // DC motor (inductance neglected: electrical time constant << 1 ms), current-limited driver
  const double motor_speed = gear_ratio_ * wheel_speed_radps;
  const double current =
      std::clamp((voltage_v_ - kt_ * motor_speed) / resistance_ohm_, -current_limit_a_,
                 current_limit_a_);
  motor_torque_nm_ = gear_ratio_ * kt_ * current;

  // gearbox and bearing friction at the wheel
  const double friction = viscous_ * wheel_speed_radps +
                          coulomb_ * std::tanh(wheel_speed_radps / kCoulombSpeedRadps);
  return motor_torque_nm_ - friction;
}

}  // namespace twistbench
