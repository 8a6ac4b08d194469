#include "sim/plant/drive_train.hpp"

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
      ki_(m.velocity_loop_ki_v_per_rad),
      rotor_inertia_at_wheel_(m.motor_rotor_inertia_kgm2 * m.gear_ratio * m.gear_ratio) {}

double WheelDrive::max_torque_nm() const { return gear_ratio_ * kt_ * current_limit_a_; }

double WheelDrive::Step(double setpoint_radps, double wheel_speed_radps, double dt_s,
                        const DriveFaults& faults) {
  // PI on the wheel speed, clamped to the battery; the integral stops while clamped
  const double error = setpoint_radps - wheel_speed_radps;
  const double unclamped = kp_ * error + ki_ * (integral_ + error * dt_s);
  voltage_v_ = std::clamp(unclamped, -battery_v_, battery_v_);
  if (voltage_v_ == unclamped) integral_ += error * dt_s;

  // DC motor (inductance neglected: electrical time constant << 1 ms), current-limited driver;
  // a dead zone swallows small voltages, a failed motor gives nothing
  const double applied_v = std::abs(voltage_v_) < faults.dead_zone_v ? 0.0 : voltage_v_;
  const double motor_speed = gear_ratio_ * (wheel_speed_radps + gap_speed_radps_);
  const double limit_a = current_limit_a_ * faults.current_scale;
  const double current =
      faults.failed
          ? 0.0
          : std::clamp((applied_v - kt_ * motor_speed) / resistance_ohm_, -limit_a, limit_a);
  motor_torque_nm_ = gear_ratio_ * kt_ * current;

  // backlash: torque passes only while the motor side presses against one end of the play;
  // in between the rotor crosses the play on its own inertia
  if (faults.backlash_rad > 0.0 && rotor_inertia_at_wheel_ > 0.0) {
    const double half = 0.5 * faults.backlash_rad;
    const bool pressing = (gap_rad_ >= half && motor_torque_nm_ > 0.0) ||
                          (gap_rad_ <= -half && motor_torque_nm_ < 0.0);
    if (!pressing) {
      gap_speed_radps_ += motor_torque_nm_ / rotor_inertia_at_wheel_ * dt_s;
      gap_rad_ += gap_speed_radps_ * dt_s;
      if (std::abs(gap_rad_) >= half) {
        gap_rad_ = std::copysign(half, gap_rad_);
        gap_speed_radps_ = 0.0;  // the teeth meet: the rotor takes the wheel's speed
      }
      motor_torque_nm_ = 0.0;
    }
  } else {
    gap_rad_ = 0.0;
    gap_speed_radps_ = 0.0;
  }

  // gearbox and bearing friction at the wheel
  const double friction =
      viscous_ * wheel_speed_radps + coulomb_ * std::tanh(wheel_speed_radps / kCoulombSpeedRadps);
  return motor_torque_nm_ - friction;
}

}  // namespace twistbench
