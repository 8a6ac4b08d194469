// payload: a mass fixed at an offset from the axle centre (physics engines)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct Payload {
  double mass_kg = 0.0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< its centre in the robot frame
  template <typename List>
  void ListValues(List& list) const {
    list("mass_kg", mass_kg);
    list("offset_m", offset_m);
  }
};

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  Payload v;
  RequireInto(map, "mass_kg", Bound::kPositive, v.mass_kg);
  ReadVector(map, "offset_m", false, v.offset_m);
  spec.values = v;
}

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
      .keys = {"start_s", "duration_s", "mass_kg", "offset_m"},
      .physics_only = true,
      .read = Read,
      .values = ValuesOf<Payload>,
      .physics = Physics,
      .payload = Held,
  };
  return kind;
}

}  // namespace twistbench::disturbances
