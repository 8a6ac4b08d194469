// motor_torque_scale: a motor's current (torque) limit scaled (physics engines)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct MotorTorqueScale {
  double scale = 1.0;  ///< factor on the current limit (>= 0)
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(scale, {.key = "scale",
                      .rule = Rule::kNonNegative,
                      .doc = "factor on the limit",
                      .need = Need::kRequired}));
  }
};

const MotorTorqueScale& Of(const DisturbanceSpec& d) { return d.Values<MotorTorqueScale>(); }

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).scale == 1.0; }

void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  FaultSelectedWheels(s, t_s, physics, [&](DriveFaults& f) { f.current_scale *= Of(s).scale; });
}

}  // namespace

const DisturbanceKind& MotorTorqueScaleKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kMotorTorqueScale,
      .name = "motor_torque_scale",
      .physics_only = true,
      .wheel = true,
      .doc = "Multiplies the motor's current (torque) limit by `scale`.",
      .schema = SchemaOf<MotorTorqueScale>,
      .key_rows = KeyRowsOf<MotorTorqueScale>,
      .read = ReadDeclared<MotorTorqueScale>,
      .values = ValuesOf<MotorTorqueScale>,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
