#pragma once
/// The simulated robot's sensors, shared by every physics engine: quantised wheel encoders and
/// a z gyro sampled at its own rate with its bias and seeded noise (robot.sensors). An engine
/// feeds it the wheels' angles and the chassis's body-z rate after each physics step; Read()
/// gives the HAL's SensorState, with wheel speeds estimated from the ticks since the last read.

#include <array>
#include <cstdint>
#include <random>

#include "sim/hal/robot_hardware.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// A tyre's slip ratio, (surface - ground) / max(|surface|, |ground|, 1 mm/s): its tread's
/// speed (its absolute spin times its radius) against its centre's speed over the floor.
double SlipRatio(double surface_mps, double ground_mps);

/// A wheel command written through the HAL, taken as the velocity loops' set-points in `held`;
/// a non-finite one is refused and `held` kept.
HalStatus HoldWheelCommand(const WheelSpeeds& command, WheelSpeeds& held);

class PlantSensors {
 public:
  /// Preconditions: physics_rate_hz > 0, sensors.gyro_rate_hz > 0.
  PlantSensors(const RobotModel& model, const SensorSpec& sensors, double physics_rate_hz,
               std::uint64_t seed);

  /// After each physics step: each wheel's rotation relative to the chassis since the start
  /// (unwrapped, rad, positive rolling forward; [right, left]) and the chassis's angular rate
  /// about its own z axis, rad/s.
  void Update(const std::array<double, 2>& wheel_angle_rad, double body_z_radps);

  /// The sensors at time t_s into `out`.
  void Read(double t_s, SensorState& out);

  const std::array<double, 2>& wheel_angle_rad() const { return wheel_angle_rad_; }

 private:
  std::int64_t Ticks(int wheel) const;

  SensorSpec spec_;
  double ticks_per_rev_;
  double dt_s_;
  int gyro_every_steps_;
  long step_count_ = 0;
  std::array<double, 2> wheel_angle_rad_{};
  double gyro_sample_radps_ = 0.0;
  double gyro_angle_rad_ = 0.0;
  std::mt19937_64 gyro_rng_;
  double last_read_t_s_ = 0.0;
  std::array<std::int64_t, 2> last_read_ticks_{};
  bool has_read_ = false;
};

}  // namespace twistbench
