// robot.backend: mujoco, the same Pioneer in MuJoCo (docs/mujoco.md)
#include "sim/hal/backend_factory.hpp"
#include "sim/mujoco/mujoco_robot.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const std::any& config) {
  return MadeRobot::Simulated(
      std::make_unique<MujocoRobot>(std::any_cast<const MujocoRobotConfig&>(config)));
}

MadeRobot MakeEngine(const PlantConfig& plant) {
  MujocoRobotConfig config;
  static_cast<PlantConfig&>(config) = plant;
  return Make(config);
}

}  // namespace

const BackendFactory& MujocoBackend() {
  static const BackendFactory factory{.make = Make, .make_engine = MakeEngine};
  return factory;
}

}  // namespace twistbench
