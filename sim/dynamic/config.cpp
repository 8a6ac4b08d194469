// The dynamic robot's config from the scenario: the plant's geometry, robot.dynamic.theta and
// the initial pose
#include <any>

#include "sim/dynamic/dynamic_robot.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

std::any DynamicConfigOf(const Scenario& scenario, const RobotModel& plant_model) {
  return DynamicRobotConfig{plant_model.geometry, scenario.robot.dynamic.theta,
                            scenario.robot.initial_pose};
}

}  // namespace twistbench
