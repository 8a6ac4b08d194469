// robot.backend: dynamic, the velocity response identified on real Pioneer 3-DX robots
#include "sim/dynamic/dynamic_robot.hpp"
#include "sim/hal/backend_factory.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const std::any& config) {
  const auto& c = std::any_cast<const DynamicRobotConfig&>(config);
  return MadeRobot::Simulated(std::make_unique<DynamicRobot>(c.geometry, c.theta, c.initial_pose));
}

}  // namespace

const BackendFactory& DynamicBackend() {
  static const BackendFactory factory{.make = Make};
  return factory;
}

}  // namespace twistbench
