// robot.backend: dynamic, the velocity response identified on real Pioneer 3-DX robots
#include "sim/dynamic/dynamic_robot.hpp"
#include "sim/hal/backend_factory.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const Scenario& scenario, const RobotModel& plant_model) {
  return MadeRobot::Simulated(std::make_unique<DynamicRobot>(
      plant_model.geometry, scenario.robot.dynamic.theta, scenario.robot.initial_pose));
}

}  // namespace

const BackendFactory& DynamicBackend() {
  static const BackendFactory factory{.make = Make};
  return factory;
}

}  // namespace twistbench
