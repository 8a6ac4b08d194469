// motor_dead_zone: motor voltages below a threshold give no torque (physics engines)

#include <algorithm>

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct MotorDeadZone {
  double dead_zone_v = 0.0;  ///< |voltage| below this gives no torque
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(
        dead_zone_v,
        {.key = "dead_zone_v", .unit = "V", .rule = Rule::kNonNegative, .need = Need::kRequired}));
  }
};

const MotorDeadZone& Of(const DisturbanceSpec& d) { return d.Values<MotorDeadZone>(); }

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).dead_zone_v == 0.0; }

// the widest dead zone wins
void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  FaultSelectedWheels(s, t_s, physics, [&](DriveFaults& f) {
    f.dead_zone_v = std::max(f.dead_zone_v, Of(s).dead_zone_v);
  });
}

}  // namespace

const DisturbanceKind& MotorDeadZoneKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kMotorDeadZone,
      .name = "motor_dead_zone",
      .physics_only = true,
      .wheel = true,
      .doc =
          "A motor voltage below `dead_zone_v` in size gives no torque; the widest of several "
          "wins.",
      .schema = SchemaOf<MotorDeadZone>,
      .key_rows = KeyRowsOf<MotorDeadZone>,
      .read = ReadDeclared<MotorDeadZone>,
      .values = ValuesOf<MotorDeadZone>,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
