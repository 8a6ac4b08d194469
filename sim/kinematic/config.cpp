// The kinematic robot's config from the scenario: the plant's geometry and the initial pose
#include <any>

#include "sim/kinematic/kinematic_robot.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

std::any KinematicConfigOf(const Scenario& scenario, const RobotModel& plant_model) {
  return KinematicRobotConfig{plant_model.geometry, scenario.robot.initial_pose};
}

}  // namespace twistbench
