// motor_failure: a motor gives no torque, the wheel runs free (physics engines)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  FaultSelectedWheels(s, t_s, physics, [](DriveFaults& f) { f.failed = true; });
}

}  // namespace

// no keys besides the window and `wheel`; a dead motor always acts
const DisturbanceKind& MotorFailureKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kMotorFailure,
      .name = "motor_failure",
      .physics_only = true,
      .wheel = true,
      .doc = "The motor gives no torque: the wheel runs free.",
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
