#pragma once
/// Internal to sim/scenario: what a force and a torque share (force.cpp, torque.cpp): the
/// profile-dependent keys, the zero-vector no-op, the activity of an impulse and the physics.

#include "sim/scenario/disturbance.hpp"
#include "sim/scenario/disturbance_kind.hpp"
#include "sim/scenario/disturbance_loader.hpp"
#include "sim/scenario/loader_helpers.hpp"

namespace twistbench::scenario_internal {

/// Reads profile, window, frame, the vector (force_n / impulse_ns, or torque_nm / impulse_nms)
/// and the profile's parameters; `point_m` too for a force.
void ReadWrench(const MapReader& map, const DisturbanceContext& context, bool is_force,
                DisturbanceSpec& spec);

/// A zero force, torque or impulse, whatever its profile.
bool WrenchIsNoOp(const DisturbanceSpec& spec);

/// An impulse acts in the period it is given in; any other profile over its window.
bool WrenchActive(const DisturbanceSpec& spec, double t_s, double period_s);

/// Pushes (a force) or twists (a torque) the chassis by the profile's vector at t_s: an impulse
/// once, at the first step at or after start_s; any other profile over its window.
void WrenchPhysics(const DisturbanceSpec& spec, double t_s, PhysicsState& state,
                   DisturbancePhysics& physics, bool is_force);

}  // namespace twistbench::scenario_internal
