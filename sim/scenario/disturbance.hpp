#pragma once
/// Scenario disturbances and parameter errors, as plain structs (SI units, radians). Loaded from
/// a scenario's `disturbances:` list and `parameter_errors:` map (docs/disturbances.md). What
/// each type reads and does is its `DisturbanceKind`, one file per type in
/// sim/scenario/disturbances/ (sim/scenario/disturbance_kind.hpp); its hooks are applied behind
/// the HAL by sim/run/disturbed_robot.hpp (command and sensor paths, any backend), and the
/// physics of the bullet-only types by the Bullet robot.

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/types.hpp"

namespace twistbench {

enum class DisturbanceType {
  // forces on the chassis (bullet)
  kForce,   ///< a force at a point of the chassis
  kTorque,  ///< a torque on the chassis
  // terrain (bullet)
  kFrictionPatch,  ///< a polygon of floor with its own friction
  kRamp,           ///< a static ramp: slope up, flat top, slope down
  kBump,           ///< a static box on the floor (a step or a bump)
  // payload (bullet)
  kPayload,  ///< a mass fixed at an offset from the axle centre
  // actuators
  kMotorTorqueScale,  ///< bullet: a motor's current (torque) limit scaled
  kMotorFailure,      ///< bullet: a motor gives no torque (the wheel runs free)
  kMotorDeadZone,     ///< bullet: motor voltages below a threshold give no torque
  kBacklash,          ///< bullet: gear backlash between motor and wheel
  kCommandDelay,      ///< any backend: commands reach the robot n periods late, plus jitter
  kCommandDrop,       ///< any backend: a command is lost with a probability
  kVelocityInput,     ///< any backend: bias plus sinusoid added to the commanded v and w
  // sensors (any backend)
  kEncoderNoise,  ///< white noise on the tick counts at each read
  kEncoderSlip,   ///< a fraction of a wheel's rotation is not counted
  kOdometryNoise, ///< each counted increment off by a random share: error growing with distance
  kGyroBias,      ///< a constant gyro bias
  kGyroDrift,     ///< a gyro bias growing linearly with time
};

/// Time profile of a force or torque.
enum class Profile {
  kImpulse,   ///< `vector` is an impulse (N s or N m s), applied once at start_s
  kPulse,     ///< `vector` held over the window (duration_s required)
  kConstant,  ///< `vector` held over the window
  kSine,      ///< vector * sin(2 pi f (t - start_s) + phase)
  kRandom,    ///< first-order low-pass filtered white noise, `vector` its standard deviation
};

enum class DisturbanceFrame { kWorld, kBody };
enum class WheelSelect { kRight, kLeft, kBoth };

/// One entry of `disturbances:`. Only the fields of its type are meaningful (its kind's reader
/// fills them).
struct DisturbanceSpec {
  DisturbanceType type = DisturbanceType::kForce;
  int index = 0;               ///< position in the list, for messages and the log
  std::uint64_t stream = 0;    ///< random stream: a hash of the entry's own text (not its position)
  double start_s = 0.0;        ///< start of the window
  double duration_s = INFINITY;  ///< length of the window; infinity: until the end of the run

  // force, torque
  Profile profile = Profile::kConstant;
  DisturbanceFrame frame = DisturbanceFrame::kWorld;
  Eigen::Vector3d vector = Eigen::Vector3d::Zero();   ///< force_n / torque_nm / impulse (see Profile)
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  ///< force: point in the robot frame (axle centre on the floor; x forward, z up)
  double frequency_hz = 0.0;  ///< sine: frequency; velocity_input: sinusoid frequency
  double phase_rad = 0.0;     ///< sine, velocity_input: phase
  double cutoff_hz = 1.0;     ///< random: low-pass cut-off

  // terrain
  std::vector<Eigen::Vector2d> polygon_m;  ///< friction_patch: region on the floor (>= 3 points)
  double friction = 0.9;                   ///< friction_patch: wheel and caster friction in it
  double lateral_friction = NAN;           ///< friction_patch: along the axle (NaN: = friction)
  Pose2 pose;                ///< ramp, bump: centre on the floor and heading (x along the length)
  double length_m = 0.0;     ///< bump: length; ramp: length of the flat top
  double width_m = 0.0;      ///< ramp, bump: width
  double height_m = 0.0;     ///< ramp, bump: height
  double run_m = 0.0;        ///< ramp: horizontal length of each slope

  // payload
  double mass_kg = 0.0;                                ///< payload mass
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  ///< payload centre in the robot frame

  // actuators
  WheelSelect wheel = WheelSelect::kBoth;  ///< motor_*, backlash, encoder_*
  double scale = 1.0;           ///< motor_torque_scale: factor on the current limit (>= 0)
  double dead_zone_v = 0.0;     ///< motor_dead_zone: |voltage| below this gives no torque
  double backlash_rad = 0.0;    ///< backlash: total play at the wheel
  int delay_periods = 0;        ///< command_delay: whole control periods
  double jitter_s = 0.0;        ///< command_delay: extra delay, uniform in [0, jitter_s]
  double probability = 0.0;     ///< command_drop: chance that a command is lost
  double v_bias_mps = 0.0;      ///< velocity_input
  double w_bias_radps = 0.0;    ///< velocity_input
  double v_amplitude_mps = 0.0;     ///< velocity_input: sinusoid amplitude on v
  double w_amplitude_radps = 0.0;   ///< velocity_input: sinusoid amplitude on w

  // sensors
  double std_ticks = 0.0;          ///< encoder_noise: standard deviation per read
  double slip_fraction = 0.0;      ///< encoder_slip: share of rotation not counted, [0, 1)
  double std_fraction = 0.0;       ///< odometry_noise: standard deviation of each increment's share
  double bias_radps = 0.0;         ///< gyro_bias
  double drift_radps_per_s = 0.0;  ///< gyro_drift: bias = drift * (t - start_s)

  /// End of the window.
  double end_s() const { return start_s + duration_s; }
  /// In the window at t (impulses: the first physics step at or after start_s).
  bool InWindow(double t_s) const { return t_s >= start_s && t_s < end_s(); }
};

/// True when `select` covers wheel `wheel` (0 right, 1 left).
inline bool Selects(WheelSelect select, int wheel) {
  return select == WheelSelect::kBoth || (select == WheelSelect::kRight) == (wheel == 0);
}

/// The name of a type as written in YAML ("force", "friction_patch", ...).
const char* DisturbanceTypeName(DisturbanceType type);

/// True for the types that act on the physics (refused on the kinematic backend).
bool IsPhysicsOnly(DisturbanceType type);

/// True when the entry can have no effect (zero magnitude): it never shows as active, so a zero
/// entry leaves the log byte-identical to none.
bool IsNoOp(const DisturbanceSpec& spec);

/// One parameter's error: the plant's value against the believed one (the model file, or
/// controller.d_m for d).
struct ParameterError {
  bool relative = true;  ///< plant = believed * (1 + value); else plant = believed + value
  double value = 0.0;
  double Apply(double believed) const { return relative ? believed * (1.0 + value) : believed + value; }
};

/// `parameter_errors:` what the controller and the odometry believe (the model file and
/// controller.d_m) against what the plant is.
struct ParameterErrors {
  std::optional<ParameterError> wheel_radius;  ///< both drive wheels' radius
  std::optional<ParameterError> track;         ///< wheel centre to wheel centre
  std::optional<ParameterError> mass;          ///< the chassis mass (bullet)
  std::optional<ParameterError> inertia;       ///< the chassis inertia, every axis (bullet)
  std::optional<ParameterError> d;             ///< the true offset of the controlled point
};

}  // namespace twistbench
