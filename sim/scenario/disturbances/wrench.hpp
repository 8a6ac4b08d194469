#pragma once
/// Internal to sim/scenario: what a force and a torque share (force.cpp, torque.cpp): the
/// profile-dependent keys, the zero-vector no-op, the activity of an impulse and the physics.

#include <Eigen/Core>

#include "sim/scenario/disturbance.hpp"
#include "sim/scenario/disturbance_kind.hpp"
#include "sim/scenario/disturbance_loader.hpp"
#include "sim/scenario/yaml_reader.hpp"

namespace twistbench::yaml_read {

/// Time profile of a force or torque.
enum class Profile {
  kImpulse,   ///< `vector` is an impulse (N s or N m s), applied once at start_s
  kPulse,     ///< `vector` held over the window (duration_s required)
  kConstant,  ///< `vector` held over the window
  kSine,      ///< vector * sin(2 pi f (t - start_s) + phase)
  kRandom,    ///< first-order low-pass filtered white noise, `vector` its standard deviation
};

/// The values of a force or a torque.
struct Wrench {
  Profile profile = Profile::kConstant;
  DisturbanceFrame frame = DisturbanceFrame::kWorld;
  Eigen::Vector3d vector =
      Eigen::Vector3d::Zero();  ///< force_n / torque_nm / impulse (see Profile)
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< force: point in the robot frame (axle
                                                      ///< centre on the floor; x forward, z up)
  double frequency_hz = 0.0;                          ///< sine
  double phase_rad = 0.0;                             ///< sine
  double cutoff_hz = 1.0;                             ///< random: low-pass cut-off
  template <typename List>
  void ListValues(List& list) const {
    list("profile", profile);
    list("frame", frame);
    list("vector", vector);
    list("point_m", point_m);
    list("frequency_hz", frequency_hz);
    list("phase_rad", phase_rad);
    list("cutoff_hz", cutoff_hz);
  }
};

/// Reads profile, window, frame, the vector (force_n / impulse_ns, or torque_nm / impulse_nms)
/// and the profile's parameters into a `Wrench`; `point_m` too for a force.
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

}  // namespace twistbench::yaml_read
