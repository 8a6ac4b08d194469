// backlash: gear backlash between motor and wheel (physics engines)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct Backlash {
  double backlash_rad = 0.0;  ///< total play at the wheel
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need, schema::Written;
    a.Visit(F(backlash_rad, {.key = "backlash_deg",
                             .unit = "deg",
                             .rule = Rule::kNonNegative,
                             .doc = "total play at the wheel",
                             .need = Need::kRequired,
                             .written = Written::kDegrees}));
  }
};

const Backlash& Of(const DisturbanceSpec& d) { return d.Values<Backlash>(); }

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
      .physics_only = true,
      .wheel = true,
      .doc = "Total gear play between the motor and the wheel.",
      .schema = SchemaOf<Backlash>,
      .key_rows = KeyRowsOf<Backlash>,
      .read = ReadDeclared<Backlash>,
      .values = ValuesOf<Backlash>,
      .is_no_op = IsNoOp,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
