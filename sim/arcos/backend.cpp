// robot.backend: arcos, a robot (or MobileSim, or `twistbench serve`) over ARCOS
// (docs/arcos.md): a robot with its own world, so no plant and no injected disturbances (the
// loader refuses them)
#include "sim/arcos/arcos_robot.hpp"
#include "sim/hal/backend_factory.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const std::any& config) {
  MadeRobot m;
  m.robot =
      std::make_unique<arcos::ArcosRobot>(std::any_cast<const arcos::ArcosRobotConfig&>(config));
  return m;
}

}  // namespace

const BackendFactory& ArcosBackend() {
  static const BackendFactory factory{.make = Make};
  return factory;
}

}  // namespace twistbench
