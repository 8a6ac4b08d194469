// backlash: gear backlash between motor and wheel (bullet)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  if (const auto deg = RequireNumber(map, "backlash_deg", Bound::kNonNegative)) {
    spec.backlash_rad = DegToRad(*deg);
  }
}

bool IsNoOp(const DisturbanceSpec& spec) { return spec.backlash_rad == 0.0; }

// plays add up
void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  FaultSelectedWheels(s, t_s, physics, [&](DriveFaults& f) { f.backlash_rad += s.backlash_rad; });
}

}  // namespace

const DisturbanceKind& BacklashKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kBacklash,
      .name = "backlash",
      .keys = {"start_s", "duration_s", "wheel", "backlash_deg"},
      .physics_only = true,
      .read = Read,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
