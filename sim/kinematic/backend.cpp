// robot.backend: kinematic, the paper's unicycle (eq. 1)
#include "sim/hal/backend_factory.hpp"
#include "sim/kinematic/kinematic_robot.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const std::any& config) {
  const auto& c = std::any_cast<const KinematicRobotConfig&>(config);
  return MadeRobot::Simulated(std::make_unique<KinematicRobot>(c.geometry, c.initial_pose));
}

}  // namespace

const BackendFactory& KinematicBackend() {
  static const BackendFactory factory{.make = Make};
  return factory;
}

}  // namespace twistbench
