#include "sim/plant/plant_sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "controller/check.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench {

double SlipRatio(double surface_mps, double ground_mps) {
  const double scale = std::max({std::abs(surface_mps), std::abs(ground_mps), 1e-3});
  return (surface_mps - ground_mps) / scale;
}

HalStatus HoldWheelCommand(const WheelSpeeds& command, WheelSpeeds& held) {
  if (!std::isfinite(command.right_radps) || !std::isfinite(command.left_radps)) {
    return HalStatus::Error("write: non-finite wheel command");
  }
  held = command;
  return HalStatus::Ok();
}

PlantSensors::PlantSensors(const RobotModel& model, const SensorSpec& sensors,
                           double physics_rate_hz, std::uint64_t seed)
    : spec_(sensors),
      ticks_per_rev_(model.encoder_ticks_per_wheel_rev),
      dt_s_(1.0 / physics_rate_hz),
      gyro_every_steps_(
          std::max(1, static_cast<int>(std::lround(physics_rate_hz / sensors.gyro_rate_hz)))),
      gyro_rng_(StreamSeed(seed, kGyroNoiseStream)) {
  TB_DEMAND(physics_rate_hz > 0.0 && sensors.gyro_rate_hz > 0.0);
}

void PlantSensors::Update(const std::array<double, 2>& wheel_angle_rad, double body_z_radps) {
  wheel_angle_rad_ = wheel_angle_rad;
  // the gyro samples the chassis's body-z rate at its own rate
  ++step_count_;
  if (step_count_ % gyro_every_steps_ == 0) {
    const double noise = spec_.gyro_noise_std_radps > 0.0
                             ? spec_.gyro_noise_std_radps * StandardNormal(gyro_rng_)
                             : 0.0;
    gyro_sample_radps_ = body_z_radps + spec_.gyro_bias_radps + noise;
    gyro_angle_rad_ += gyro_sample_radps_ * dt_s_ * gyro_every_steps_;
  }
}

std::int64_t PlantSensors::Ticks(int wheel) const {
  return static_cast<std::int64_t>(
      std::floor(wheel_angle_rad_[wheel] * ticks_per_rev_ / (2.0 * std::numbers::pi)));
}

void PlantSensors::Read(double t_s, SensorState& s) {
  s.t_s = t_s;
  s.ticks_per_wheel_rev = ticks_per_rev_;
  s.encoder_ticks = {Ticks(0), Ticks(1)};
  // wheel speeds estimated from the ticks since the last read
  if (has_read_ && t_s > last_read_t_s_) {
    const double rad_per_tick = 2.0 * std::numbers::pi / s.ticks_per_wheel_rev;
    const double dt = t_s - last_read_t_s_;
    s.wheel_speeds.right_radps =
        static_cast<double>(s.encoder_ticks[0] - last_read_ticks_[0]) * rad_per_tick / dt;
    s.wheel_speeds.left_radps =
        static_cast<double>(s.encoder_ticks[1] - last_read_ticks_[1]) * rad_per_tick / dt;
  }
  has_read_ = true;
  last_read_t_s_ = t_s;
  last_read_ticks_ = s.encoder_ticks;
  s.gyro_z_radps = gyro_sample_radps_;
  s.gyro_angle_rad = gyro_angle_rad_;
}

}  // namespace twistbench
