// payload: a mass fixed at an offset from the axle centre (bullet)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  RequireInto(map, "mass_kg", Bound::kPositive, spec.mass_kg);
  ReadVector(map, "offset_m", false, spec.offset_m);
}

// fixed to the chassis over the window
void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  physics.HoldPayload(s.InWindow(t_s));
}

}  // namespace

// a mass (> 0 by validation) always acts
const DisturbanceKind& PayloadKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kPayload,
      .name = "payload",
      .keys = {"start_s", "duration_s", "mass_kg", "offset_m"},
      .physics_only = true,
      .read = Read,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
