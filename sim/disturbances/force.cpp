// force: a force at a point of the chassis (physics engines)

#include <cmath>
#include <numbers>

#include "sim/disturbances/kinds.hpp"
#include "sim/disturbances/wrench.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

void Read(const MapReader& map, const DisturbanceContext& context, DisturbanceSpec& spec) {
  ReadWrench(map, context, true, spec);
}

// an arrow along the force; a sine pushes either way; a random force is drawn along its
// standard deviations
PushMark Push(const DisturbanceSpec& spec, const Pose2& pose, double t_s) {
  const Wrench& d = spec.Values<Wrench>();
  Eigen::Vector3d direction = d.vector;
  if (d.frame == DisturbanceFrame::kBody) {
    direction.head<2>() = Rotated(pose.theta_rad, d.vector.head<2>());
  }
  if (d.profile == Profile::kSine) {
    const double phase =
        2.0 * std::numbers::pi * d.frequency_hz * (t_s - spec.start_s) + d.phase_rad;
    if (std::sin(phase) < 0.0) direction = -direction;
  }
  return PushMark{direction, d.point_m};
}

void Physics(const DisturbanceSpec& spec, double t_s, PhysicsState& state,
             DisturbancePhysics& physics) {
  WrenchPhysics(spec, t_s, state, physics, true);
}

}  // namespace

const DisturbanceKind& ForceKind() {
  static const DisturbanceKind kind = WrenchKind({
      .type = DisturbanceType::kForce,
      .name = "force",
      .doc = "Pushes the chassis at `point_m` (a force off the centre of mass also turns it), over "
             "the window or once (`impulse`).",
      .rules =
          "`force_n` is required, except for `impulse`, which takes `impulse_ns` instead; `pulse` "
          "needs a `duration_s` and `impulse` takes none.",
      .read = Read,
      .physics = Physics,
      .push = Push,
  });
  return kind;
}

}  // namespace twistbench::disturbances
