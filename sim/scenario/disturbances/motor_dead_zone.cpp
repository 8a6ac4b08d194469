// motor_dead_zone: motor voltages below a threshold give no torque (physics engines)

#include <algorithm>

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct MotorDeadZone {
  double dead_zone_v = 0.0;  ///< |voltage| below this gives no torque
  template <typename List>
  void ListValues(List& list) const {
    list("dead_zone_v", dead_zone_v);
  }
};

const MotorDeadZone& Of(const DisturbanceSpec& d) { return d.Values<MotorDeadZone>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  MotorDeadZone v;
  RequireInto(map, "dead_zone_v", Bound::kNonNegative, v.dead_zone_v);
  spec.values = v;
}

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
      .keys = {"start_s", "duration_s", "wheel", "dead_zone_v"},
      .physics_only = true,
      .read = Read,
      .values = ValuesOf<MotorDeadZone>,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
