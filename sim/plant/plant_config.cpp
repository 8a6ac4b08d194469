#include "sim/plant/plant_config.hpp"

namespace twistbench {

PlantConfig PlantConfigOf(const Scenario& scenario, const RobotModel& plant_model) {
  PlantConfig config;
  config.model = plant_model;
  config.initial_pose = scenario.robot.initial_pose;
  config.physics_rate_hz = scenario.physics_rate_hz;
  config.sensors = scenario.robot.sensors;
  config.seed = scenario.seed;
  config.disturbances = scenario.disturbances;
  if (scenario.parameter_errors.inertia) {
    config.chassis_inertia_scale = scenario.parameter_errors.inertia->Apply(1.0);
  }
  return config;
}

}  // namespace twistbench
