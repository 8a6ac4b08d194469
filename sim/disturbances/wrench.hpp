#pragma once
/// Internal to sim/disturbances: what a force and a torque share (force.cpp, torque.cpp): the
/// profile-dependent keys, the zero-vector no-op, the activity of an impulse and the physics.

#include <array>

#include <Eigen/Core>

#include "controller/schema_field.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/disturbances/reading.hpp"
#include "sim/scenario/disturbance.hpp"

namespace twistbench::yaml_read {

/// Time profile of a force or torque.
enum class Profile {
  kImpulse,   ///< `vector` is an impulse (N s or N m s), applied once at start_s
  kPulse,     ///< `vector` held over the window (duration_s required)
  kConstant,  ///< `vector` held over the window
  kSine,      ///< vector * sin(2 pi f (t - start_s) + phase)
  kRandom,    ///< first-order low-pass filtered white noise, `vector` its standard deviation
};
constexpr std::array<schema::Named<Profile>, 5> YamlNames(Profile) {
  return {{{"impulse", Profile::kImpulse},
           {"pulse", Profile::kPulse},
           {"constant", Profile::kConstant},
           {"sine", Profile::kSine},
           {"random", Profile::kRandom}}};
}

/// The values of a force or a torque. Its keys depend on the profile, so the reader
/// (`ReadWrench`) reads all but `frame` and `point_m`; the vector is one member under four keys,
/// two per type (`only`).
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
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Written, schema::ReadBy;
    a.Visit(F(profile,
              {.key = "profile", .doc = "see the profiles below", .read_by = ReadBy::kOwnCode}));
    a.Visit(
        F(frame, {.key = "frame",
                  .doc = "`world` fixes the vector's direction; `body` turns it with the robot"}));
    a.Visit(F(vector, {.key = "force_n",
                       .unit = "N",
                       .doc = "the vector; `random`: its standard deviation per axis, each >= 0",
                       .fallback = "required but with `impulse`",
                       .read_by = ReadBy::kOwnCode,
                       .only = "force"}));
    a.Visit(F(vector, {.key = "impulse_ns",
                       .unit = "N s",
                       .doc = "`impulse` only: given once, at `start_s`",
                       .fallback = "required with `impulse`",
                       .read_by = ReadBy::kOwnCode,
                       .only = "force"}));
    a.Visit(F(vector, {.key = "torque_nm",
                       .unit = "N m",
                       .doc = "the vector; `random`: its standard deviation per axis, each >= 0",
                       .fallback = "required but with `impulse`",
                       .read_by = ReadBy::kOwnCode,
                       .only = "torque"}));
    a.Visit(F(vector, {.key = "impulse_nms",
                       .unit = "N m s",
                       .doc = "`impulse` only: given once, at `start_s`",
                       .fallback = "required with `impulse`",
                       .read_by = ReadBy::kOwnCode,
                       .only = "torque"}));
    a.Visit(F(point_m, {.key = "point_m",
                        .unit = "m",
                        .doc = "robot frame: the axle centre on the floor, x forward, z up",
                        .only = "force"}));
    a.Visit(F(frequency_hz, {.key = "frequency_hz",
                             .unit = "Hz",
                             .rule = Rule::kPositive,
                             .doc = "`sine` only, and required by it",
                             .fallback = "none",
                             .read_by = ReadBy::kOwnCode}));
    a.Visit(F(phase_rad, {.key = "phase_deg",
                          .unit = "deg",
                          .doc = "`sine` only",
                          .written = Written::kDegrees,
                          .read_by = ReadBy::kOwnCode}));
    a.Visit(F(cutoff_hz, {.key = "cutoff_hz",
                          .unit = "Hz",
                          .rule = Rule::kPositive,
                          .doc = "`random` only: the low-pass cut-off",
                          .read_by = ReadBy::kOwnCode}));
  }
};

/// Reads the profile, window, the vector (force_n / impulse_ns, or torque_nm / impulse_nms) and
/// the profile's parameters into a `Wrench`, after the archive has read `frame` (and a force's
/// `point_m`).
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

namespace twistbench::disturbances {

/// A force's or a torque's kind: `own` (its type, name, docs, reader and hooks) with what the
/// two share filled in: a physics type whose window depends on the profile, the `Wrench`
/// struct's schema, rows and listing, and the no-op and activity tests.
DisturbanceKind WrenchKind(DisturbanceKind own);

}  // namespace twistbench::disturbances
