#include "sim/scenario/disturbance.hpp"

namespace twistbench {

const char* DisturbanceTypeName(DisturbanceType type) {
  switch (type) {
    case DisturbanceType::kForce:
      return "force";
    case DisturbanceType::kTorque:
      return "torque";
    case DisturbanceType::kFrictionPatch:
      return "friction_patch";
    case DisturbanceType::kRamp:
      return "ramp";
    case DisturbanceType::kBump:
      return "bump";
    case DisturbanceType::kPayload:
      return "payload";
    case DisturbanceType::kMotorTorqueScale:
      return "motor_torque_scale";
    case DisturbanceType::kMotorFailure:
      return "motor_failure";
    case DisturbanceType::kMotorDeadZone:
      return "motor_dead_zone";
    case DisturbanceType::kBacklash:
      return "backlash";
    case DisturbanceType::kCommandDelay:
      return "command_delay";
    case DisturbanceType::kCommandDrop:
      return "command_drop";
    case DisturbanceType::kVelocityInput:
      return "velocity_input";
    case DisturbanceType::kEncoderNoise:
      return "encoder_noise";
    case DisturbanceType::kEncoderSlip:
      return "encoder_slip";
    case DisturbanceType::kOdometryNoise:
      return "odometry_noise";
    case DisturbanceType::kGyroBias:
      return "gyro_bias";
    case DisturbanceType::kGyroDrift:
      return "gyro_drift";
  }
  return "";
}

bool IsPhysicsOnly(DisturbanceType type) {
  switch (type) {
    case DisturbanceType::kForce:
    case DisturbanceType::kTorque:
    case DisturbanceType::kFrictionPatch:
    case DisturbanceType::kRamp:
    case DisturbanceType::kBump:
    case DisturbanceType::kPayload:
    case DisturbanceType::kMotorTorqueScale:
    case DisturbanceType::kMotorFailure:
    case DisturbanceType::kMotorDeadZone:
    case DisturbanceType::kBacklash:
      return true;
    case DisturbanceType::kCommandDelay:
    case DisturbanceType::kCommandDrop:
    case DisturbanceType::kVelocityInput:
    case DisturbanceType::kEncoderNoise:
    case DisturbanceType::kEncoderSlip:
    case DisturbanceType::kOdometryNoise:
    case DisturbanceType::kGyroBias:
    case DisturbanceType::kGyroDrift:
      return false;
  }
  return false;
}

bool IsNoOp(const DisturbanceSpec& spec) {
  switch (spec.type) {
    // a zero force, torque or impulse, whatever its profile
    case DisturbanceType::kForce:
    case DisturbanceType::kTorque:
      return spec.vector == Eigen::Vector3d::Zero();
    // geometry, a mass (> 0 by validation) and a dead motor always act
    case DisturbanceType::kFrictionPatch:
    case DisturbanceType::kRamp:
    case DisturbanceType::kBump:
    case DisturbanceType::kPayload:
    case DisturbanceType::kMotorFailure:
      return false;
    case DisturbanceType::kMotorTorqueScale:
      return spec.scale == 1.0;
    case DisturbanceType::kMotorDeadZone:
      return spec.dead_zone_v == 0.0;
    case DisturbanceType::kBacklash:
      return spec.backlash_rad == 0.0;
    case DisturbanceType::kCommandDelay:
      return spec.delay_periods == 0 && spec.jitter_s == 0.0;
    case DisturbanceType::kCommandDrop:
      return spec.probability == 0.0;
    case DisturbanceType::kVelocityInput:
      return spec.v_bias_mps == 0.0 && spec.w_bias_radps == 0.0 && spec.v_amplitude_mps == 0.0 &&
             spec.w_amplitude_radps == 0.0;
    case DisturbanceType::kEncoderNoise:
      return spec.std_ticks == 0.0;
    case DisturbanceType::kEncoderSlip:
      return spec.slip_fraction == 0.0;
    case DisturbanceType::kOdometryNoise:
      return spec.std_fraction == 0.0;
    case DisturbanceType::kGyroBias:
      return spec.bias_radps == 0.0;
    case DisturbanceType::kGyroDrift:
      return spec.drift_radps_per_s == 0.0;
  }
  return false;
}

}  // namespace twistbench
