#include "sim/firmware/motion_firmware.hpp"

#include <algorithm>
#include <cmath>

#include "controller/check.hpp"

namespace twistbench {

double FirmwareRamp(double x, double target, double up, double down) {
  const double step = (std::abs(target) > std::abs(x) && target * x >= 0.0) ? up : down;
  if (target > x) return std::min(target, x + step);
  return std::max(target, x - step);
}

MotionFirmware::MotionFirmware(const FirmwareLimits& limits, const DriveGeometry& geometry)
    : limits_(limits), geometry_(geometry) {
  TB_DEMAND(limits.trans_accel_mps2 > 0.0 && limits.trans_decel_mps2 > 0.0 &&
            limits.rot_accel_radps2 > 0.0 && limits.rot_decel_radps2 > 0.0 &&
            limits.trans_vel_max_mps > 0.0 && limits.rot_vel_max_radps > 0.0);
  TB_DEMAND(geometry.wheel_radius_m > 0.0 && geometry.track_m > 0.0);
}

void MotionFirmware::SetWheels(const WheelSpeeds& wheels_radps) {
  setpoint_ = TwistFromWheelSpeeds(wheels_radps, geometry_);
}

void MotionFirmware::Stop(bool at_once) {
  setpoint_ = {};
  if (at_once) velocity_ = {};
}

Twist2 MotionFirmware::Update(double dt_s) {
  const FirmwareLimits& l = limits_;
  const double v = std::clamp(setpoint_.v_mps, -l.trans_vel_max_mps, l.trans_vel_max_mps);
  const double w = std::clamp(setpoint_.w_radps, -l.rot_vel_max_radps, l.rot_vel_max_radps);
  velocity_.v_mps =
      FirmwareRamp(velocity_.v_mps, v, l.trans_accel_mps2 * dt_s, l.trans_decel_mps2 * dt_s);
  velocity_.w_radps =
      FirmwareRamp(velocity_.w_radps, w, l.rot_accel_radps2 * dt_s, l.rot_decel_radps2 * dt_s);
  return velocity_;
}

}  // namespace twistbench
