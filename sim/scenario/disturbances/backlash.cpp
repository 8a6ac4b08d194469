// backlash: gear backlash between motor and wheel (physics engines)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct Backlash {
  double backlash_rad = 0.0;  ///< total play at the wheel
  template <typename List>
  void ListValues(List& list) const {
    list("backlash_rad", backlash_rad);
  }
};

const Backlash& Of(const DisturbanceSpec& d) { return d.Values<Backlash>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  Backlash v;
  if (const auto deg = RequireNumber(map, "backlash_deg", Bound::kNonNegative)) {
    v.backlash_rad = DegToRad(*deg);
  }
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).backlash_rad == 0.0; }

// plays add up
void Physics(const DisturbanceSpec& s, double t_s, PhysicsState&, DisturbancePhysics& physics) {
  FaultSelectedWheels(s, t_s, physics,
                      [&](DriveFaults& f) { f.backlash_rad += Of(s).backlash_rad; });
}

}  // namespace

const DisturbanceKind& BacklashKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kBacklash,
      .name = "backlash",
      .keys = {"start_s", "duration_s", "wheel", "backlash_deg"},
      .physics_only = true,
      .read = Read,
      .values = ValuesOf<Backlash>,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
