// robot.backend: mujoco, the same Pioneer in MuJoCo (docs/mujoco.md)
#include "sim/hal/backend_factory.hpp"
#include "sim/mujoco/mujoco_robot.hpp"

namespace twistbench {

namespace {

MadeRobot MakeEngine(const PlantConfig& plant) {
  MujocoRobotConfig config;
  static_cast<PlantConfig&>(config) = plant;
  return MadeRobot::Simulated(std::make_unique<MujocoRobot>(config));
}

MadeRobot Make(const Scenario& scenario, const RobotModel& plant_model) {
  return MakeEngine(PlantConfigOf(scenario, plant_model));
}

}  // namespace

const BackendFactory& MujocoBackend() {
  static const BackendFactory factory{.make = Make, .make_engine = MakeEngine};
  return factory;
}

}  // namespace twistbench
