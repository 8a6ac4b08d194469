// robot.backend: bullet, the rigid-body Pioneer in Bullet (docs/bullet.md)
#include "sim/bullet/bullet_robot.hpp"
#include "sim/hal/backend_factory.hpp"

namespace twistbench {

namespace {

MadeRobot Make(const std::any& config) {
  return MadeRobot::Simulated(
      std::make_unique<BulletRobot>(std::any_cast<const BulletRobotConfig&>(config)));
}

MadeRobot MakeEngine(const PlantConfig& plant) {
  BulletRobotConfig config;
  static_cast<PlantConfig&>(config) = plant;
  return Make(config);
}

}  // namespace

const BackendFactory& BulletBackend() {
  static const BackendFactory factory{.make = Make, .make_engine = MakeEngine};
  return factory;
}

}  // namespace twistbench
