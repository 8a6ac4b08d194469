// torque: a torque on the chassis (physics engines)

#include "sim/disturbances/kinds.hpp"
#include "sim/disturbances/wrench.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

void Read(const MapReader& map, const DisturbanceContext& context, DisturbanceSpec& spec) {
  ReadWrench(map, context, false, spec);
}

void Physics(const DisturbanceSpec& spec, double t_s, PhysicsState& state,
             DisturbancePhysics& physics) {
  WrenchPhysics(spec, t_s, state, physics, false);
}

}  // namespace

const DisturbanceKind& TorqueKind() {
  static const DisturbanceKind kind = WrenchKind({
      .type = DisturbanceType::kTorque,
      .name = "torque",
      .doc = "Twists the chassis (z: about the vertical), over the window or once (`impulse`).",
      .rules = "`torque_nm` is required, except for `impulse`, which takes `impulse_nms` instead; "
               "`pulse` needs a `duration_s` and `impulse` takes none.",
      .read = Read,
      .physics = Physics,
  });
  return kind;
}

}  // namespace twistbench::disturbances
