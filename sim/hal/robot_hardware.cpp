#include "sim/hal/robot_hardware.hpp"

#include <cmath>
#include <numbers>

#include "controller/check.hpp"

namespace twistbench {

HalStatus RobotHardware::Configure() {
  if (state_ != State::kUnconfigured) return HalStatus::Error("configure: already configured");
  HalStatus st = DoConfigure();
  if (st.ok) state_ = State::kInactive;
  return st;
}

HalStatus RobotHardware::Activate() {
  if (state_ != State::kInactive) return HalStatus::Error("activate: robot is not inactive");
  HalStatus st = DoActivate();
  if (st.ok) state_ = State::kActive;
  return st;
}

HalStatus RobotHardware::Deactivate() {
  if (state_ != State::kActive) return HalStatus::Error("deactivate: robot is not active");
  HalStatus st = DoDeactivate();
  state_ = State::kInactive;
  return st;
}

HalStatus RobotHardware::Read(double t_s, SensorState& out) {
  if (state_ == State::kUnconfigured) return HalStatus::Error("read: robot is not configured");
  out = SensorState{};
  return DoRead(t_s, out);
}

HalStatus RobotHardware::Write(double t_s, const WheelSpeeds& command) {
  if (state_ != State::kActive) return HalStatus::Error("write: robot is not active");
  return DoWrite(t_s, command);
}

void ReadIdealSensors(double t_s, const WheelSpeeds& wheels, double w_radps,
                      double heading_unwrapped_rad, const Pose2& pose,
                      const double (&wheel_angle_rad)[2], SensorState& s) {
  s.t_s = t_s;
  s.wheel_speeds = wheels;
  s.gyro_z_radps = w_radps;
  s.gyro_angle_rad = heading_unwrapped_rad;
  s.has_reported_pose = true;
  s.reported_pose = pose;
  s.ticks_per_wheel_rev = 2.0 * std::numbers::pi * 1e6;
  for (int i = 0; i < 2; ++i) {
    s.encoder_ticks[i] = static_cast<std::int64_t>(std::llround(wheel_angle_rad[i] * 1e6));
  }
}

}  // namespace twistbench
