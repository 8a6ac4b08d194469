// motor_torque_scale: a motor's current (torque) limit scaled (physics engines)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct MotorTorqueScale {
  double scale = 1.0;  ///< factor on the current limit (>= 0)
  template <typename List>
  void ListValues(List& list) const {
    list("scale", scale);
  }
};

const MotorTorqueScale& Of(const DisturbanceSpec& d) { return d.Values<MotorTorqueScale>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  MotorTorqueScale v;
  RequireInto(map, "scale", Bound::kNonNegative, v.scale);
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).scale == 1.0; }

void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  FaultSelectedWheels(s, t_s, physics, [&](DriveFaults& f) { f.current_scale *= Of(s).scale; });
}

}  // namespace

const DisturbanceKind& MotorTorqueScaleKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kMotorTorqueScale,
      .name = "motor_torque_scale",
      .keys = {"start_s", "duration_s", "wheel", "scale"},
      .physics_only = true,
      .read = Read,
      .values = ValuesOf<MotorTorqueScale>,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
