#pragma once
/// One drive wheel's drive train: the firmware's PI velocity loop driving a DC motor through a
/// gearbox. Pure computation (no Bullet): the torque saturates at the driver's current limit and
/// falls with speed through the back-EMF against the battery voltage.

#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

class WheelDrive {
 public:
  /// Takes the drive-train parameters of `model`.
  explicit WheelDrive(const RobotModel& model);

  /// Advances the velocity loop by dt_s for a set-point and a measured wheel speed (both at the
  /// wheel, rad/s) and returns the net torque on the wheel about its axle, N m (motor torque
  /// less gearbox friction).
  double Step(double setpoint_radps, double wheel_speed_radps, double dt_s,
              const DriveFaults& faults = DriveFaults{});

  /// Forgets the loop's integral.
  void Reset() { integral_ = 0.0; }

  double motor_torque_nm() const { return motor_torque_nm_; }  ///< at the wheel, last step
  double voltage_v() const { return voltage_v_; }              ///< applied, last step
  /// The largest torque the driver can give at the wheel: G k_t I_max.
  double max_torque_nm() const;

 private:
  double gear_ratio_, battery_v_, kt_, resistance_ohm_, current_limit_a_;
  double viscous_, coulomb_, kp_, ki_;
  double rotor_inertia_at_wheel_;  // rotor inertia times gear_ratio^2, kg m^2
  double integral_ = 0.0;          // of the speed error, rad
  // backlash: where the motor side sits in the play (at the wheel, relative to the wheel), and
  // its speed while it crosses the play
  double gap_rad_ = 0.0;
  double gap_speed_radps_ = 0.0;
  double motor_torque_nm_ = 0.0;
  double voltage_v_ = 0.0;
};

}  // namespace twistbench
