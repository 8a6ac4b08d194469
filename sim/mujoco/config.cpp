// The MuJoCo robot's config from the scenario: what every engine is built from (PlantConfigOf)
#include <any>

#include "sim/mujoco/mujoco_robot.hpp"
#include "sim/plant/plant_config.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

std::any MujocoConfigOf(const Scenario& scenario, const RobotModel& plant_model) {
  MujocoRobotConfig config;
  static_cast<PlantConfig&>(config) = PlantConfigOf(scenario, plant_model);
  return config;
}

}  // namespace twistbench
