// payload: a mass fixed at an offset from the axle centre (physics engines)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct Payload {
  double mass_kg = 0.0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< its centre in the robot frame
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(mass_kg,
              {.key = "mass_kg", .unit = "kg", .rule = Rule::kPositive, .need = Need::kRequired}));
    a.Visit(F(offset_m, {.key = "offset_m", .unit = "m", .doc = "its centre in the robot frame"}));
  }
};

PayloadMass Held(const DisturbanceSpec& d) {
  const Payload& v = d.Values<Payload>();
  return {v.mass_kg, v.offset_m};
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
      .physics_only = true,
      .doc =
          "A mass fixed to the chassis at `offset_m` (robot frame) over the window; it moves the "
          "centre of mass and raises the wheel torques.",
      .schema = SchemaOf<Payload>,
      .key_rows = KeyRowsOf<Payload>,
      .read = ReadDeclared<Payload>,
      .values = ValuesOf<Payload>,
      .physics = Physics,
      .payload = Held,
  };
  return kind;
}

}  // namespace twistbench::disturbances
