// The Bullet robot's config from the scenario: what every engine is built from
// (PlantConfigOf) and robot.bullet
#include <any>

#include "sim/bullet/bullet_robot.hpp"
#include "sim/plant/plant_config.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

std::any BulletConfigOf(const Scenario& scenario, const RobotModel& plant_model) {
  BulletRobotConfig config;
  static_cast<PlantConfig&>(config) = PlantConfigOf(scenario, plant_model);
  config.solver_iterations = scenario.robot.bullet.solver_iterations;
  return config;
}

}  // namespace twistbench
