// robot.backend: bullet, the rigid-body Pioneer in Bullet (docs/bullet.md)
#include "sim/bullet/bullet_robot.hpp"
#include "sim/hal/backend_factory.hpp"

namespace twistbench {

namespace {

MadeRobot Build(const BulletRobotConfig& config) {
  return MadeRobot::Simulated(std::make_unique<BulletRobot>(config));
}

MadeRobot Make(const Scenario& scenario, const RobotModel& plant_model) {
  BulletRobotConfig config;
  static_cast<PlantConfig&>(config) = PlantConfigOf(scenario, plant_model);
  config.solver_iterations = scenario.robot.bullet.solver_iterations;
  return Build(config);
}

MadeRobot MakeEngine(const PlantConfig& plant) {
  BulletRobotConfig config;
  static_cast<PlantConfig&>(config) = plant;
  return Build(config);
}

}  // namespace

const BackendFactory& BulletBackend() {
  static const BackendFactory factory{.make = Make, .make_engine = MakeEngine};
  return factory;
}

}  // namespace twistbench
