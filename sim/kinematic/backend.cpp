// robot.backend: kinematic, the paper's unicycle (eq. 1)
#include "sim/hal/backend_factory.hpp"
#include "sim/kinematic/kinematic_robot.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const Scenario& scenario, const RobotModel& plant_model) {
  return MadeRobot::Simulated(
      std::make_unique<KinematicRobot>(plant_model.geometry, scenario.robot.initial_pose));
}

}  // namespace

const BackendFactory& KinematicBackend() {
  static const BackendFactory factory{.make = Make};
  return factory;
}

}  // namespace twistbench
