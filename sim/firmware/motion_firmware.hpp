#pragma once
/// The Pioneer's motion firmware without the protocol: translation and rotation set-points,
/// capped at TransVelMax/RotVelMax and ramped at TransAccel/TransDecel/RotAccel/RotDecel once
/// per firmware cycle, as ARCOS (and MobileSim) do. Independent-wheel commands (VEL2) are
/// "recomposed at the server into their translation and rotation components and the
/// corresponding limits and (de)accelerations get applied" (ARCOS manual). Pure and
/// time-driven; one piece of code serves every backend and `twistbench serve`.

#include "controller/types.hpp"
#include "sim/scenario/firmware_limits.hpp"

namespace twistbench {

class MotionFirmware {
 public:
  /// Preconditions: accelerations and caps > 0 (infinity allowed), geometry positive.
  MotionFirmware(const FirmwareLimits& limits, const DriveGeometry& geometry);

  /// VEL + RVEL: the translation and rotation set-points.
  void SetTwist(const Twist2& setpoint) { setpoint_ = setpoint; }
  /// VEL2: wheel surface speeds recomposed into translation and rotation.
  void SetWheels(const WheelSpeeds& wheels_radps);
  /// RVEL alone (heading mode writes it every cycle).
  void SetRotation(double w_radps) { setpoint_.w_radps = w_radps; }
  void SetTranslation(double v_mps) { setpoint_.v_mps = v_mps; }
  /// STOP (at the decelerations) or E-STOP / motors off (at once).
  void Stop(bool at_once);

  /// Advances the ramps by dt_s (one firmware cycle): caps first, then at most the
  /// acceleration (moving |x| away from zero) or deceleration (toward zero, and through it)
  /// times dt_s. Returns the velocity the wheels are driven at.
  Twist2 Update(double dt_s);

  Twist2 setpoint() const { return setpoint_; }
  Twist2 velocity() const { return velocity_; }
  /// The wheel speeds of the ramped velocity.
  WheelSpeeds Wheels() const { return WheelSpeedsFromTwist(velocity_, geometry_); }

  FirmwareLimits& limits() { return limits_; }
  const FirmwareLimits& limits() const { return limits_; }
  const DriveGeometry& geometry() const { return geometry_; }

 private:
  FirmwareLimits limits_;
  DriveGeometry geometry_;
  Twist2 setpoint_;  // as commanded, before the caps
  Twist2 velocity_;  // ramped
};

/// Moves x toward target by at most `up` (|x| growing, same sign) or `down` (|x| shrinking or
/// changing sign).
double FirmwareRamp(double x, double target, double up, double down);

}  // namespace twistbench
