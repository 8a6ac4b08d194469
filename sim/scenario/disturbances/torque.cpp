// torque: a torque on the chassis (physics engines)

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/wrench.hpp"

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
  static const DisturbanceKind kind{
      .type = DisturbanceType::kTorque,
      .name = "torque",
      .keys = {"start_s", "duration_s", "profile", "frame", "torque_nm", "impulse_nms",
               "frequency_hz", "phase_deg", "cutoff_hz"},
      .physics_only = true,
      .window = WindowKeys::kByProfile,
      .read = Read,
      .values = ValuesOf<Wrench>,
      .is_no_op = WrenchIsNoOp,
      .active = WrenchActive,
      .physics = Physics,
  };
  return kind;
}

}  // namespace twistbench::disturbances
