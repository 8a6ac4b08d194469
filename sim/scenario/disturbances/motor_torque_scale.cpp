// motor_torque_scale: a motor's current (torque) limit scaled (bullet)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  RequireInto(map, "scale", Bound::kNonNegative, spec.scale);
}

bool IsNoOp(const DisturbanceSpec& spec) { return spec.scale == 1.0; }

void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  FaultSelectedWheels(s, t_s, physics, [&](DriveFaults& f) { f.current_scale *= s.scale; });
}

}  // namespace

const DisturbanceKind& MotorTorqueScaleKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kMotorTorqueScale,
      .name = "motor_torque_scale",
      .keys = {"start_s", "duration_s", "wheel", "scale"},
      .physics_only = true,
      .read = Read,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
