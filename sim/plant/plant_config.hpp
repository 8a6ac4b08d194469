#pragma once
/// What a physics engine's robot is built from, whichever the engine (sim/bullet/,
/// sim/mujoco/): the model, where it stands, the step, its sensors and its disturbances.

#include <cstdint>
#include <vector>

#include "sim/scenario/scenario.hpp"

namespace twistbench {

struct PlantConfig {
  RobotModel model;                                ///< physical parameters
  Pose2 initial_pose;                              ///< axle centre on the floor at t = 0
  double physics_rate_hz = kDefaultPhysicsRateHz;  ///< the fixed step is 1 / physics_rate_hz
  SensorSpec sensors;                              ///< gyro rate, noise, bias
  std::uint64_t seed = 0;                          ///< randomness of the sensors and disturbances
  /// The scenario's disturbances; the robot runs the physics hooks of the physics ones
  /// (forces, terrain, payload, motor faults: sim/disturbances/disturbance_kind.hpp) and ignores
  /// the rest.
  std::vector<DisturbanceSpec> disturbances;
  double chassis_inertia_scale = 1.0;  ///< parameter error on the chassis inertia
};

/// The scenario's plant for a physics engine: `plant_model` (the model file's with the parameter
/// errors applied), the scenario's pose, step, sensors, seed, disturbances and inertia error.
PlantConfig PlantConfigOf(const Scenario& scenario, const RobotModel& plant_model);

}  // namespace twistbench
