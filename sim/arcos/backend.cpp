// robot.backend: arcos, a robot (or MobileSim, or `twistbench serve`) over ARCOS
// (docs/arcos.md): a robot with its own world, so no plant and no injected disturbances (the
// loader refuses them)
#include "sim/arcos/arcos_robot.hpp"
#include "sim/hal/backend_factory.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const Scenario& scenario, const RobotModel& /*plant_model*/) {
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
  MadeRobot m;
  m.robot = std::make_unique<arcos::ArcosRobot>(config);
  return m;
}

}  // namespace

const BackendFactory& ArcosBackend() {
  static const BackendFactory factory{.make = Make};
  return factory;
}

}  // namespace twistbench
