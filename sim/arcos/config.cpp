// The ARCOS client's config from the scenario: robot.arcos, the believed geometry (the robot's
// own is the real one), the initial pose and robot.firmware's limits when given
#include <any>

#include "sim/arcos/arcos_robot.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

std::any ArcosConfigOf(const Scenario& scenario, const RobotModel& /*plant_model*/) {
  arcos::ArcosRobotConfig config;
  const ArcosSpec& spec = scenario.robot.arcos;
  config.host = spec.host;
  config.port = spec.port;
  config.device = spec.device;
  config.baud = spec.baud;
  config.timeout_s = spec.timeout_s;
  config.command = spec.command == ArcosCommand::kVel2 ? arcos::DriveCommand::kVel2
                                                       : arcos::DriveCommand::kVelRvel;
  config.geometry = scenario.robot.model.geometry;
  config.initial_pose = scenario.robot.initial_pose;
  if (scenario.robot.firmware.given) config.firmware_limits = scenario.robot.firmware.limits;
  config.speed = spec.speed;
  config.lockstep = spec.clock == ArcosClock::kLockstep;
  return config;
}

}  // namespace twistbench
