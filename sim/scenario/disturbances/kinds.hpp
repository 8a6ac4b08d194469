#pragma once
/// Internal to sim/scenario: the kind of each disturbance type, one per file in this folder,
/// gathered in order by `DisturbanceKinds()` (sim/scenario/disturbance.cpp).

#include "sim/scenario/disturbance_kind.hpp"

namespace twistbench::disturbances {

const DisturbanceKind& ForceKind();             ///< force.cpp
const DisturbanceKind& TorqueKind();            ///< torque.cpp
const DisturbanceKind& FrictionPatchKind();     ///< friction_patch.cpp
const DisturbanceKind& RampKind();              ///< ramp.cpp
const DisturbanceKind& BumpKind();              ///< bump.cpp
const DisturbanceKind& PayloadKind();           ///< payload.cpp
const DisturbanceKind& MotorTorqueScaleKind();  ///< motor_torque_scale.cpp
const DisturbanceKind& MotorFailureKind();      ///< motor_failure.cpp
const DisturbanceKind& MotorDeadZoneKind();     ///< motor_dead_zone.cpp
const DisturbanceKind& BacklashKind();          ///< backlash.cpp
const DisturbanceKind& CommandDelayKind();      ///< command_delay.cpp
const DisturbanceKind& CommandDropKind();       ///< command_drop.cpp
const DisturbanceKind& VelocityInputKind();     ///< velocity_input.cpp
const DisturbanceKind& EncoderNoiseKind();      ///< encoder_noise.cpp
const DisturbanceKind& EncoderSlipKind();       ///< encoder_slip.cpp
const DisturbanceKind& OdometryNoiseKind();     ///< odometry_noise.cpp
const DisturbanceKind& GyroBiasKind();          ///< gyro_bias.cpp
const DisturbanceKind& GyroDriftKind();         ///< gyro_drift.cpp

/// While `spec` is in its window at t_s, calls `fault(DriveFaults&)` on each wheel it selects
/// (the actuator types' physics hooks).
template <typename Fault>
void FaultSelectedWheels(const DisturbanceSpec& spec, double t_s, DisturbancePhysics& physics,
                         Fault fault) {
  if (!spec.InWindow(t_s)) return;
  for (int wheel : {0, 1}) {
    if (Selects(spec.wheel, wheel)) fault(physics.Faults(wheel));
  }
}

}  // namespace twistbench::disturbances
