#pragma once
/// A scenario as plain structs, SI units and radians, paths absolute. Produced by
/// LoadScenario() (sim/loader/scenario_loader.hpp) after full validation.

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "controller/check.hpp"
#include "controller/error_model.hpp"
#include "controller/excitation.hpp"
#include "controller/metrics.hpp"
#include "controller/path_family.hpp"
#include "controller/reference.hpp"
#include "controller/schema_field.hpp"
#include "controller/tracking_controller.hpp"
#include "controller/types.hpp"
#include "sim/scenario/backend_types.hpp"  // generated from the backend folders
#include "sim/scenario/disturbance.hpp"
#include "sim/scenario/firmware_limits.hpp"

namespace twistbench {

/// Physical model of the robot (models/pioneer3dx.yaml, where each value's source is given).
/// Lengths along the robot's x axis are measured from the drive-axle centre, positive backwards
/// where the name says "behind".
/// De La Cruz and Carelli's velocity model identified on a real Pioneer 3-DX (no laser), as the
/// UFES AuRoRA platform ships it: the model file's `dynamic_theta` (models/pioneer3dx.yaml).
inline constexpr std::array<double, 6> kPioneer3dxDynamicTheta = {0.5338, 0.2168,  -0.0134,
                                                                  0.9560, -0.0843, 1.0590};

struct RobotModel {
  std::string name;                            ///< e.g. "pioneer3dx"
  DriveGeometry geometry;                      ///< wheel radius and track
  double mass_kg = 9.0;                        ///< total mass
  double max_wheel_speed_radps = 12.3;         ///< no-load top wheel speed
  double wheel_width_m = 0.045;                ///< drive-wheel tyre width
  double caster_wheel_radius_m = 0.0375;       ///< rear caster wheel radius
  double caster_swivel_behind_axle_m = 0.19;   ///< caster swivel axis behind the drive axle
  double caster_trail_m = 0.026;               ///< caster wheel centre behind its swivel axis
  double com_behind_axle_m = 0.06;             ///< centre of mass behind the drive axle
  double com_height_m = 0.16;                  ///< centre of mass above the floor
  double body_length_m = 0.511;                ///< footprint length (bumpers included)
  double body_width_m = 0.381;                 ///< body width (without the wheels)
  double body_height_m = 0.217;                ///< body height above the floor
  double encoder_ticks_per_wheel_rev = 76600;  ///< quadrature counts per wheel revolution

  // masses (the chassis gets mass_kg less the wheels and the caster)
  double wheel_mass_kg = 0.5;   ///< one drive wheel with its tyre
  double caster_mass_kg = 0.2;  ///< the caster wheel and fork

  // contact with the floor (dimensionless coefficients, floor coefficient 1)
  double wheel_friction = 0.9;               ///< drive tyre, along its rolling direction
  double wheel_lateral_friction = 0.9;       ///< drive tyre, along the axle
  double wheel_rolling_friction_m = 0.001;   ///< rolling-resistance lever arm of a drive wheel
  double caster_friction = 0.5;              ///< caster tyre
  double caster_rolling_friction_m = 0.001;  ///< rolling-resistance lever arm of the caster

  // drive train, per wheel: DC motor, gearbox and the firmware's velocity loop
  double gear_ratio = 38.3;                       ///< motor turns per wheel turn
  double battery_voltage_v = 12.0;                ///< supply, the limit of the motor voltage
  double motor_torque_constant_nm_per_a = 0.025;  ///< k_t (= back-EMF constant in V s/rad)
  double motor_resistance_ohm = 2.3;              ///< winding resistance
  double motor_current_limit_a = 5.2;             ///< driver current limit
  double motor_rotor_inertia_kgm2 = 6e-6;         ///< rotor, seen at the wheel times gear_ratio^2
  double drive_viscous_friction_nm_per_radps = 0.005;  ///< at the wheel
  double drive_coulomb_friction_nm = 0.05;             ///< at the wheel
  double velocity_loop_kp_v_per_radps = 5.0;  ///< firmware PI, volts per wheel rad/s of error
  double velocity_loop_ki_v_per_rad = 50.0;   ///< firmware PI integral gain
  FirmwareLimits firmware;                    ///< the motion firmware's ramps and caps
  /// De La Cruz and Carelli's velocity model, identified on real Pioneer 3-DX robots (robot.
  /// backend: dynamic): th1..th6 of dv/dt = (th3/th1) w^2 - (th4/th1) v + v_ref/th1,
  /// dw/dt = -(th5/th2) v w - (th6/th2) w + w_ref/th2
  std::array<double, 6> dynamic_theta = kPioneer3dxDynamicTheta;

  /// The model file's keys: every one required, in the file's order.
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need, schema::ReadBy;
    constexpr Rule kPos = Rule::kPositive, kNonNeg = Rule::kNonNegative;
    const auto m = [&](double& v, std::string_view key, std::string_view unit, Rule rule,
                       std::string_view doc) {
      a.Visit(F(v, {.key = key, .unit = unit, .rule = rule, .doc = doc, .need = Need::kRequired}));
    };
    a.Visit(F(name, {.key = "name",
                     .doc = "the robot's name",
                     .type = "string",
                     .need = Need::kRequired,
                     .read_by = ReadBy::kOwnCode}));
    m(mass_kg, "mass_kg", "kg", kPos, "total mass");
    m(geometry.wheel_radius_m, "wheel_radius_m", "m", kPos, "R, the drive wheels' radius");
    m(geometry.track_m, "track_m", "m", kPos, "L, wheel centre to wheel centre");
    m(max_wheel_speed_radps, "max_wheel_speed_radps", "rad/s", kPos, "no-load top wheel speed");
    m(wheel_width_m, "wheel_width_m", "m", kPos, "drive-wheel tyre width");
    m(caster_wheel_radius_m, "caster_wheel_radius_m", "m", kPos, "rear caster wheel radius");
    m(caster_swivel_behind_axle_m, "caster_swivel_behind_axle_m", "m", kPos,
      "caster swivel axis behind the drive axle");
    m(caster_trail_m, "caster_trail_m", "m", kPos, "caster wheel centre behind its swivel axis");
    m(com_behind_axle_m, "com_behind_axle_m", "m", kPos, "centre of mass behind the drive axle");
    m(com_height_m, "com_height_m", "m", kPos, "centre of mass above the floor");
    m(body_length_m, "body_length_m", "m", kPos, "footprint length, bumpers included");
    m(body_width_m, "body_width_m", "m", kPos, "body width, without the wheels");
    m(body_height_m, "body_height_m", "m", kPos, "body height above the floor");
    m(encoder_ticks_per_wheel_rev, "encoder_ticks_per_wheel_rev", "", kPos,
      "quadrature counts per wheel revolution");
    m(wheel_mass_kg, "wheel_mass_kg", "kg", kPos, "one drive wheel with its tyre");
    m(caster_mass_kg, "caster_mass_kg", "kg", kPos,
      "the caster wheel and fork (the chassis gets the rest of mass_kg)");
    m(wheel_friction, "wheel_friction", "", kPos,
      "drive tyre along its rolling direction (floor coefficient 1)");
    m(wheel_lateral_friction, "wheel_lateral_friction", "", kPos, "drive tyre along the axle");
    m(wheel_rolling_friction_m, "wheel_rolling_friction_m", "m", kNonNeg,
      "rolling-resistance lever arm of a drive wheel");
    m(caster_friction, "caster_friction", "", kPos, "caster tyre");
    m(caster_rolling_friction_m, "caster_rolling_friction_m", "m", kNonNeg,
      "rolling-resistance lever arm of the caster");
    m(gear_ratio, "gear_ratio", "", kPos, "motor turns per wheel turn");
    m(battery_voltage_v, "battery_voltage_v", "V", kPos, "supply, the limit of the motor voltage");
    m(motor_torque_constant_nm_per_a, "motor_torque_constant_nm_per_a", "N m/A", kPos,
      "k_t (= the back-EMF constant in V s/rad)");
    m(motor_resistance_ohm, "motor_resistance_ohm", "ohm", kPos, "winding resistance");
    m(motor_current_limit_a, "motor_current_limit_a", "A", kPos, "driver current limit");
    m(motor_rotor_inertia_kgm2, "motor_rotor_inertia_kgm2", "kg m^2", kNonNeg,
      "rotor inertia, seen at the wheel times gear_ratio^2");
    m(drive_viscous_friction_nm_per_radps, "drive_viscous_friction_nm_per_radps", "N m s/rad",
      kNonNeg, "viscous friction at the wheel");
    m(drive_coulomb_friction_nm, "drive_coulomb_friction_nm", "N m", kNonNeg,
      "Coulomb friction at the wheel");
    m(velocity_loop_kp_v_per_radps, "velocity_loop_kp_v_per_radps", "V s/rad", kPos,
      "the firmware's wheel velocity PI: volts per wheel rad/s of error");
    m(velocity_loop_ki_v_per_rad, "velocity_loop_ki_v_per_rad", "V/rad", kNonNeg,
      "the velocity PI's integral gain");
    a.Visit(F(dynamic_theta,
              {.key = "dynamic_theta",
               .doc = "th1..th6 of De La Cruz and Carelli's velocity model (`robot.backend: "
                      "dynamic`, docs/identify.md): th1, th2, th4, th6 > 0",
               .need = Need::kRequired}));
    firmware.Serialize(a, true);
    m(firmware.cycle_s, "firmware_cycle_s", "s", kPos,
      "the firmware's motion cycle: the ramps advance once per cycle, rounded to a whole "
      "number of physics steps");
  }
};

/// The chassis's mass as the engines build it: the robot less its two drive wheels and caster
/// (the loader refuses a model where that is not positive).
inline double ChassisMassKg(const RobotModel& m) {
  return m.mass_kg - 2.0 * m.wheel_mass_kg - m.caster_mass_kg;
}

/// The row of `type`: generated with the enum, in its order, so every value has one.
inline const BackendTraits& TraitsOf(BackendType type) {
  const auto at = static_cast<std::size_t>(type);
  TB_DEMAND(at < std::size(kBackendTraits) && kBackendTraits[at].type == type);
  return kBackendTraits[at];
}

/// The backend's name as written in `robot.backend`.
inline const char* BackendName(BackendType type) { return TraitsOf(type).name; }

/// A backend the runner steps a model of (its clock, encoder odometry, injected disturbances).
inline bool IsSimulated(BackendType type) { return TraitsOf(type).simulated; }

/// A backend that simulates the robot's bodies and contacts (sensors, physics disturbances).
inline bool IsPhysicsEngine(BackendType type) { return TraitsOf(type).engine; }

/// True when a key declared for `backends` is taken by `type`.
inline bool BackendTakes(schema::Backends backends, BackendType type) {
  switch (backends.kind) {
    case schema::Backends::Kind::kEvery:
      return true;
    case schema::Backends::Kind::kSimulated:
      return IsSimulated(type);
    case schema::Backends::Kind::kEngine:
      return IsPhysicsEngine(type);
    case schema::Backends::Kind::kNamed:
      return backends.name == TraitsOf(type).name;
  }
  return false;
}

/// The names of the backends that take a key declared for `backends`, as the messages list
/// them: "bullet or mujoco", "bullet, kinematic or mujoco".
inline std::string BackendsTaking(schema::Backends backends) {
  std::string list;
  std::string last;
  for (const BackendTraits& traits : kBackendTraits) {
    if (!BackendTakes(backends, traits.type)) continue;
    if (!last.empty()) list += (list.empty() ? "" : ", ") + last;
    last = traits.name;
  }
  return list.empty() ? last : list + " or " + last;
}

/// How the arcos backend sends the wheel speeds.
enum class ArcosCommand {
  kVelRvel,  ///< VEL (1 mm/s) + RVEL (1 deg/s)
  kVel2,     ///< VEL2, each wheel in 20 mm/s steps
};

constexpr std::array<schema::Named<ArcosCommand>, 2> YamlNames(ArcosCommand) {
  return {{{"vel_rvel", ArcosCommand::kVelRvel}, {"vel2", ArcosCommand::kVel2}}};
}

/// Whose clock an arcos run keeps.
enum class ArcosClock {
  kWall,      ///< the robot's own: periods paced to the wall clock (times `speed`)
  kLockstep,  ///< `twistbench serve --lockstep`'s: one SIP period per PULSE, no wall clock
};

constexpr std::array<schema::Named<ArcosClock>, 2> YamlNames(ArcosClock) {
  return {{{"wall", ArcosClock::kWall}, {"lockstep", ArcosClock::kLockstep}}};
}

/// `robot.bullet:` settings of the Bullet world that change no physical parameter, only how
/// accurately it is solved (robot.backend: bullet; docs/bullet.md "Convergence").
struct BulletSpec {
  int solver_iterations = 10;  ///< sequential-impulse iterations per step, 1 .. 1000

  template <typename Archive>
  void Serialize(Archive& a) {
    a.Visit(
        schema::F(solver_iterations,
                  {.key = "solver_iterations",
                   .lo = 1,
                   .hi = 1000,
                   .doc = "`bullet` only (refused on another backend): the sequential-impulse "
                          "solver's iterations per step "
                          "([bullet.md](bullet.md#convergence-how-fine-the-physics-must-be))"}));
  }
};

/// The most control periods a run may have: each keeps a row in memory (about 600 bytes), so
/// 1e6 of them are about 600 MB. The loader refuses a longer run with file:line:col; the runner
/// refuses a Scenario built in code beyond it (docs/limits.md).
inline constexpr double kMaxRunPeriods = 1e6;

/// `robot.dynamic:` the velocity model's parameters (robot.backend: dynamic).
struct DynamicSpec {
  /// th1..th6: the model file's dynamic_theta unless given (this default, the model file's own,
  /// is what `--set robot.dynamic.theta[i]=x` fills the other five with)
  std::array<double, 6> theta = kPioneer3dxDynamicTheta;

  template <typename Archive>
  void Serialize(Archive& a) {
    a.Visit(schema::F(theta, {.key = "theta",
                              .doc = "`dynamic` only (refused on another backend): th1..th6 of "
                                     "the velocity model, th1, th2, th4, th6 > 0 (what "
                                     "`twistbench identify` writes; docs/identify.md)",
                              .fallback = "the model file's `dynamic_theta`"}));
  }
};

/// `robot.arcos:` where the ARCOS robot is (robot.backend: arcos).
struct ArcosSpec {
  std::string host = "127.0.0.1";  ///< host name or address
  int port = 8101;                 ///< TCP port, 1 .. 65535
  std::string device;              ///< a serial port (the robot's own link) instead of TCP
  int baud = 9600;                 ///< serial speed: 9600, 19200, 38400, 57600, 115200
  double timeout_s = 2.0;          ///< no handshake reply or SIP for this long fails the run
  ArcosCommand command = ArcosCommand::kVelRvel;
  double speed = 1.0;  ///< robot seconds per wall-clock second: 1 for a real robot; match
                       ///< `twistbench serve --speed` for a simulator run faster
  ArcosClock clock = ArcosClock::kWall;

  /// Read by the loader's ReadArcos (a serial device excludes host and port), documented in
  /// docs/arcos.md; port, timeout_s, command, speed and clock by the archive.
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::ReadBy;
    a.Visit(F(host, {.key = "host", .type = "string", .read_by = ReadBy::kOwnCode}));
    a.Visit(F(port, {.key = "port", .lo = 1, .hi = 65535}));
    a.Visit(F(device, {.key = "device", .type = "path", .read_by = ReadBy::kOwnCode}));
    a.Visit(F(baud, {.key = "baud", .read_by = ReadBy::kOwnCode}));
    a.Visit(F(timeout_s, {.key = "timeout_s", .unit = "s", .rule = Rule::kPositive}));
    a.Visit(F(command, {.key = "command"}));
    a.Visit(F(speed, {.key = "speed", .rule = Rule::kPositive}));
    a.Visit(F(clock, {.key = "clock",
                      .doc = "`lockstep` against `twistbench serve --lockstep`: the served "
                             "robot advances one SIP period each time this client has read a "
                             "SIP and sent its command, on no wall clock (tests, fast studies "
                             "through ARCOS); `controller.period_s` a whole number of 0.1 s SIP "
                             "periods"}));
  }
};

/// Simulated sensor settings (the Bullet backend; the kinematic one is ideal).
struct SensorSpec {
  double gyro_rate_hz = 100.0;        ///< gyro sample rate (physics_rate_hz a whole multiple)
  double gyro_noise_std_radps = 0.0;  ///< white noise per sample
  double gyro_bias_radps = 0.0;       ///< constant bias

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(
        gyro_rate_hz,
        {.key = "gyro_rate_hz", .unit = "Hz", .rule = Rule::kPositive, .doc = "gyro sample rate"}));
    a.Visit(F(gyro_noise_std_radps, {.key = "gyro_noise_std_radps",
                                     .unit = "rad/s",
                                     .rule = Rule::kNonNegative,
                                     .doc = "white noise per sample, standard deviation"}));
    a.Visit(
        F(gyro_bias_radps, {.key = "gyro_bias_radps", .unit = "rad/s", .doc = "constant bias"}));
  }
};

struct RobotSpec {
  BackendType backend = BackendType::kKinematic;
  std::filesystem::path model_file;  ///< absolute path of the model YAML
  RobotModel model;                  ///< loaded from model_file
  FirmwareSpec firmware;             ///< robot.firmware: the model's limits, overridden, or ideal
  SensorSpec sensors;
  Pose2 initial_pose;   ///< pose of the robot (axle centre) at t = 0
  ArcosSpec arcos;      ///< robot.backend: arcos only
  BulletSpec bullet;    ///< robot.backend: bullet only
  DynamicSpec dynamic;  ///< robot.backend: dynamic only

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Need, schema::ReadBy, schema::Layout, schema::Standing;
    a.Visit(F(backend, {.key = "backend",
                        .doc = kBackendDoc,
                        .type = kBackendChoices,
                        .need = Need::kRequired,
                        .read_by = ReadBy::kOwnCode}));
    a.Visit(F(model_file, {.key = "model",
                           .doc = "relative to the scenario file's folder; the model file is "
                                  "loaded strictly too ([below](#the-model-file))",
                           .type = "path",
                           .need = Need::kRequired,
                           .read_by = ReadBy::kOwnCode}));
    a.Visit(F(initial_pose, {.key = "initial_pose",
                             .doc = "the robot's axle centre at t = 0; every key optional",
                             .fallback = "zeros",
                             .layout = Layout::kOneRow}));
    a.Visit(
        F(firmware,
          {.key = "firmware",
           .doc = "the robot's motion firmware on every backend: set-points ramped at the "
                  "accelerations (> 0) and capped at the velocities (> 0), VEL2 recomposed "
                  "into v and w (`sim/firmware/`). Each key optional (the model's value). "
                  "`ideal`: no ramps, no caps (the paper's eq. 1 on `kinematic`; refused on "
                  "`arcos`, whose firmware always ramps). On `arcos` a map is sent to the "
                  "robot as SETA, SETRA, SETV, SETRV after OPEN. On `dynamic` the default is the "
                  "caps without the ramps: the identified lag holds its firmware's ramps",
           .type = "`ideal` | map `{keys}`",
           .fallback = "the model file's",
           .read_by = ReadBy::kOwnCode,
           .layout = Layout::kOneRow}));
    a.Visit(F(firmware, {.key = "firmware_accel_limits",
                         .read_by = ReadBy::kOwnCode,
                         .standing = Standing::kRetired}));
    a.Visit(F(sensors, {.key = "sensors",
                        .doc = "physics engines only (refused elsewhere: the kinematic "
                               "robot's sensors are ideal, a real robot's its own); noise drawn "
                               "from the scenario's `seed`",
                        .backends = schema::Backends::Engines(),
                        .refused_why = "the kinematic robot's sensors are ideal, a real "
                                       "robot's its own"}));
    a.Visit(F(arcos, {.key = "arcos",
                      .doc = "`arcos` only: [arcos.md](arcos.md)",
                      .type = "map `{host, port | device, baud, timeout_s, command, speed, clock}`",
                      .fallback = "required with `arcos`",
                      .read_by = ReadBy::kOwnCode,
                      .layout = Layout::kOneRow,
                      .backends = schema::Backends::Named("arcos")}));
    a.Visit(F(bullet, {.key = "bullet", .backends = schema::Backends::Named("bullet")}));
    a.Visit(F(dynamic, {.key = "dynamic", .backends = schema::Backends::Named("dynamic")}));
  }
};

enum class ReferenceType { kVelocityProfile, kWaypoints, kCsv, kMultisine };

constexpr std::array<schema::Named<ReferenceType>, 4> YamlNames(ReferenceType) {
  return {{{"waypoints", ReferenceType::kWaypoints},
           {"velocity_profile", ReferenceType::kVelocityProfile},
           {"csv", ReferenceType::kCsv},
           {"multisine", ReferenceType::kMultisine}}};
}

struct ReferenceSpec {
  ReferenceType type = ReferenceType::kWaypoints;
  Pose2 initial_pose;                        ///< velocity_profile: start of the virtual robot
  std::vector<VelocityKnot> knots;           ///< velocity_profile
  std::vector<Eigen::Vector2d> waypoints_m;  ///< waypoints (given, or drawn from path_family)
  std::optional<PathFamily> path_family;     ///< waypoints: drawn instead of given
  PlannerLimits limits;                      ///< waypoints
  std::filesystem::path file;                ///< csv: absolute path
  std::vector<ReferenceSample> table;        ///< csv: the rows read from `file`
  MultisineSpec multisine;                   ///< multisine
  double end_s = 0.0;                        ///< multisine: the run's duration_s (not a key)

  /// The keys of each type (`only`); a key of another type than the file's is an error.
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need, schema::ReadBy, schema::Layout;
    a.Visit(F(type, {.key = "type",
                     .doc = "selects the keys below",
                     .need = Need::kRequired,
                     .read_by = ReadBy::kOwnCode}));
    a.Visit(F(initial_pose, {.key = "initial_pose",
                             .doc = "the start of the virtual robot; every key optional",
                             .fallback = "zeros",
                             .layout = Layout::kOneRow,
                             .only = "velocity_profile"}));
    a.Visit(F(knots, {.key = "knots",
                      .doc = "at least one; the first `t_s` is 0; times non-decreasing; at most "
                             "two knots share a time (a step)",
                      .type = "list of `[t_s, v_mps, w_radps]`",
                      .fallback = "required",
                      .read_by = ReadBy::kOwnCode,
                      .only = "velocity_profile"}));
    a.Visit(F(waypoints_m, {.key = "waypoints_m",
                            .doc = "at least 2 points, consecutive points distinct, each "
                                   "coordinate in [-1e6, 1e6] m",
                            .type = "list of `[x, y]`, m",
                            .fallback = "required, unless `path_family`",
                            .read_by = ReadBy::kOwnCode,
                            .only = "waypoints"}));
    a.Visit(F(path_family,
              {.key = "path_family",
               .doc = "instead of `waypoints_m`: the waypoints of a path drawn from a family of "
                      "paths with sharp turns, by its `path_seed` (docs/scenario.md, \"Path "
                      "families\")",
               .fallback = "none",
               .only = "waypoints"}));
    PlannerLimits& l = limits;
    a.Visit(F(l.v_max_mps, {.key = "v_max_mps",
                            .unit = "m/s",
                            .rule = Rule::kPositive,
                            .doc = "speed limit along the path",
                            .only = "waypoints"}));
    a.Visit(F(l.a_max_mps2, {.key = "a_max_mps2",
                             .unit = "m/s^2",
                             .rule = Rule::kPositive,
                             .doc = "tangential acceleration and deceleration limit",
                             .only = "waypoints"}));
    a.Visit(F(l.w_max_radps, {.key = "w_max_radps",
                              .unit = "rad/s",
                              .rule = Rule::kPositive,
                              .doc = "yaw-rate limit, |kappa| v <= w_max",
                              .only = "waypoints"}));
    a.Visit(F(l.a_lat_max_mps2, {.key = "a_lat_max_mps2",
                                 .unit = "m/s^2",
                                 .rule = Rule::kPositive,
                                 .doc = "lateral acceleration limit, kappa v^2 <= a_lat; leave "
                                        "it out for none",
                                 .only = "waypoints"}));
    a.Visit(F(l.alpha_max_radps2,
              {.key = "alpha_max_radps2",
               .unit = "rad/s^2",
               .rule = Rule::kPositive,
               .doc = "angular-acceleration limit of the reference, |d(kappa v)/dt|: set it "
                      "within the firmware's RotAccel so that the virtual robot's own w is "
                      "feasible; leave it out for none",
               .only = "waypoints"}));
    a.Visit(F(l.ds_m, {.key = "ds_m",
                       .unit = "m",
                       .rule = Rule::kIn,
                       .lo = 1e-4,
                       .hi = 1.0,
                       .doc = "arc-length resolution of the planned path, at most 5e5 samples",
                       .only = "waypoints"}));
    a.Visit(F(l.leg_spacing_m,
              {.key = "leg_spacing_m",
               .unit = "m",
               .rule = Rule::kPositive,
               .doc = "legs longer than this get points inserted every `leg_spacing_m` before "
                      "the spline is fitted, so corners stay sharp and become slow turns (a "
                      "large value: a spline through the given points only)",
               .only = "waypoints"}));
    a.Visit(F(file, {.key = "file",
                     .doc = "relative to the scenario file's folder ([below](#csv-references))",
                     .type = "path",
                     .fallback = "required",
                     .read_by = ReadBy::kOwnCode,
                     .only = "csv"}));
    MultisineSpec& m = multisine;
    a.Visit(F(m.v_mean_mps, {.key = "v_mean_mps",
                             .unit = "m/s",
                             .doc = "the mean of v (an excitation: `controller.feedback: none` "
                                    "sends it as the command; docs/identify.md)",
                             .only = "multisine"}));
    a.Visit(F(m.v_amplitude_mps, {.key = "v_amplitude_mps",
                                  .unit = "m/s",
                                  .rule = Rule::kNonNegative,
                                  .doc = "v stays within the mean +- this: each of the n sines "
                                         "has a nth of it, with Schroeder's phases",
                                  .only = "multisine"}));
    a.Visit(
        F(m.w_mean_radps,
          {.key = "w_mean_radps", .unit = "rad/s", .doc = "the mean of w", .only = "multisine"}));
    a.Visit(F(m.w_amplitude_radps, {.key = "w_amplitude_radps",
                                    .unit = "rad/s",
                                    .rule = Rule::kNonNegative,
                                    .doc = "w stays within the mean +- this (its phases in the "
                                           "reverse order of v's)",
                                    .only = "multisine"}));
    a.Visit(F(m.frequencies_hz, {.key = "frequencies_hz",
                                 .doc = "at least one, at most 1000, each > 0 and below half "
                                        "the control rate 1 / (2 `controller.period_s`), "
                                        "distinct",
                                 .type = "list of numbers, Hz",
                                 .fallback = "required",
                                 .read_by = ReadBy::kOwnCode,
                                 .only = "multisine"}));
    a.Visit(F(m.start_s, {.key = "start_s",
                          .unit = "s",
                          .rule = Rule::kNonNegative,
                          .doc = "v = w = 0 before it (the robot at rest), the signal from it "
                                 "on; a multisine run lasts at most 20000 s",
                          .only = "multisine"}));
  }
};

/// A control law written in Python: a class in a module file, made with `params` as its
/// keyword arguments, run in a Python process of its own per run (sim/laws/python_law.hpp;
/// the contract is docs/python_laws.md's).
struct PythonLawSpec {
  std::filesystem::path module;         ///< the module file, absolute
  std::string class_name;               ///< the class in it
  std::string params_json = "{}";       ///< the keyword arguments, as a JSON object
  std::string interpreter = "python3";  ///< found on PATH unless a path
  double timeout_s = 10.0;              ///< the longest wait for one answer of the law

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::ReadBy;
    a.Visit(F(module, {.key = "module",
                       .doc = "the law's Python file, relative to the scenario file's folder",
                       .type = "path",
                       .fallback = "required with `type: python`",
                       .read_by = ReadBy::kOwnCode}));
    a.Visit(F(class_name, {.key = "class",
                           .doc = "the class in it ([python_laws.md](python_laws.md))",
                           .type = "string",
                           .fallback = "required with `type: python`",
                           .read_by = ReadBy::kOwnCode}));
    a.Visit(F(params_json, {.key = "params",
                            .doc = "the class's keyword arguments: numbers, lists of numbers, "
                                   "strings, booleans or maps of them; a study sweeps and draws "
                                   "`controller.python.params.NAME` like any key",
                            .type = "map",
                            .fallback = "none",
                            .read_by = ReadBy::kOwnCode}));
    a.Visit(F(interpreter, {.key = "interpreter",
                            .doc = "the Python that runs the law: a name found on PATH or a path "
                                   "(relative to the scenario file's folder when it has a /)",
                            .type = "string",
                            .fallback = "`python3`, found on PATH",
                            .read_by = ReadBy::kOwnCode}));
    a.Visit(F(timeout_s, {.key = "timeout_s",
                          .unit = "s",
                          .rule = Rule::kPositive,
                          .doc = "the longest the law may take to start or to answer a period "
                                 "(at most 1e6 s); beyond it the run fails"}));
  }
};

/// A control law built out of tree: a shared library of the ABI of sim/laws/law_plugin.hpp,
/// its law made with `params` for each run (sim/laws/plugin_law.hpp; docs/plugin_laws.md).
struct PluginLawSpec {
  std::filesystem::path library;   ///< the shared library, absolute (found by the loader)
  std::string params_json = "{}";  ///< its parameters, as a JSON object

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::ReadBy;
    a.Visit(F(library, {.key = "library",
                        .doc = "the plugin: a path to its shared library (relative to the "
                               "scenario file's folder), or a name without a / looked up as "
                               "NAME.so in $TWISTBENCH_PLUGIN_PATH and then in twistbench's own "
                               "`lib/twistbench/laws`",
                        .type = "path or name",
                        .fallback = "required with `type: plugin`",
                        .read_by = ReadBy::kOwnCode}));
    a.Visit(F(params_json, {.key = "params",
                            .doc = "the law's parameters, given to it as a JSON object; a study "
                                   "sweeps and draws `controller.plugin.params.NAME` like any key",
                            .type = "map",
                            .fallback = "none",
                            .read_by = ReadBy::kOwnCode}));
  }
};

/// What the controller is given as the robot's pose.
enum class FeedbackSource {
  kDefault,      ///< ground truth on the kinematic backend, odometry on Bullet and MuJoCo
  kGroundTruth,  ///< the simulator's true pose (not possible on a real robot)
  kOdometry,     ///< encoders fused with the gyro (controller/odometry.hpp)
  kNone,         ///< open loop: the command is the reference's own (v_d, w_d), no controller
};

/// kDefault has no name: it is what a file that says nothing gets.
constexpr std::array<schema::Named<FeedbackSource>, 3> YamlNames(FeedbackSource) {
  return {{{"odometry", FeedbackSource::kOdometry},
           {"ground_truth", FeedbackSource::kGroundTruth},
           {"none", FeedbackSource::kNone}}};
}

/// Where a snapshot's camera is.
enum class SnapshotCamera {
  kTop,    ///< top-down orthographic, framing the whole desired path and the scenario's terrain
  kChase,  ///< behind and above the robot's true pose, looking along its heading
  kFree,   ///< a fixed perspective camera at eye_m looking at target_m
};

/// `snapshots:` off-screen pictures of the run, rendered after it from the recorded rows (the
/// run never depends on them). Exactly one of times_s and every_s is given.
struct SnapshotSpec {
  std::vector<double> times_s;  ///< each in [0, duration_s]; the nearest period's row is drawn
  double every_s = 0.0;         ///< > 0: at 0, every_s, 2 every_s, ... <= duration_s; 0: times_s
  SnapshotCamera camera = SnapshotCamera::kTop;
  Eigen::Vector3d eye_m = Eigen::Vector3d::Zero();     ///< free camera: position in W
  Eigen::Vector3d target_m = Eigen::Vector3d::Zero();  ///< free camera: point at the centre, W
  double fov_rad = 0.7853981633974483;                 ///< free camera: vertical field of view
  std::array<int, 2> size_px = {1280, 720};            ///< image [width, height], 16 .. 8192

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::ReadBy, schema::Layout, schema::Standing;
    a.Visit(F(times_s, {.key = "times_s",
                        .doc = "at least one, each in [0, `duration_s`]; not with `every_s`",
                        .type = "list of numbers, s",
                        .fallback = "none",
                        .read_by = ReadBy::kOwnCode}));
    a.Visit(F(every_s, {.key = "every_s",
                        .unit = "s",
                        .rule = Rule::kPositive,
                        .doc = "at 0, every_s, 2 every_s, ... <= `duration_s`; not with "
                               "`times_s` (one of the two is required)",
                        .fallback = "none",
                        .standing = Standing::kUnstated}));
    a.Section({.key = "camera",
               .doc = "top-down view of the whole run, a camera behind the robot, or a free "
                      "camera: `eye_m`, `target_m` 3 numbers each (required, different), "
                      "`fov_deg` in (0, 180), default 45",
               .type = "`top` | `chase` | map `{eye_m, target_m, fov_deg}`",
               .fallback = "`top`",
               .read_by = ReadBy::kOwnCode,
               .layout = Layout::kOneRow},
              [&](auto& c) {
                c.Visit(F(eye_m, {.key = "eye_m", .read_by = ReadBy::kOwnCode}));
                c.Visit(F(target_m, {.key = "target_m", .read_by = ReadBy::kOwnCode}));
                c.Visit(F(fov_rad, {.key = "fov_deg", .read_by = ReadBy::kOwnCode}));
              });
    a.Visit(F(size_px, {.key = "size_px",
                        .doc = "each in [16, 8192]; `--set snapshots.size_px[0]=320` works without "
                               "the key in the file",
                        .type = "2 whole numbers `[width, height]`",
                        .read_by = ReadBy::kOwnCode}));
  }
};

/// `limits:` when a run has lost the robot. The formation keeps the robot Lh_d (0.3 m in the
/// paper) from the virtual robot; an |Lh_e| above lost_Lh_e_m, more than three times that
/// distance, held for lost_after_s (50 of the paper's periods, 2.5 m of reference travel at
/// 0.5 m/s) is no transient: the run ends as `lost` (docs/scenario.md).
///
/// The threshold follows the formation too: |Lh_e| above lost_Lh_d_ratio times Lh_d counts as
/// well, whichever threshold is lower, so a formation of 0.1 m is lost at 0.3 m, not at 1 m.
///
/// A run can also end `ok` while its controller has wound up far past what the robot can do: a
/// command beyond windup_ratio times the firmware's cap (TransVelMax for |v_cmd|, RotVelMax for
/// |w_cmd|, the model's or robot.firmware's, also under `ideal`, since a Pioneer passes no
/// more) in more than windup_share of the periods is flagged: a `wound_up` warning.
struct RunLimits {
  double lost_Lh_e_m = 1.0;      ///< |Lh_e| above this counts towards lost
  double lost_Lh_d_ratio = 3.0;  ///< ... and so does |Lh_e| above this times Lh_d
  double lost_after_s = 5.0;     ///< ... when it lasts this long without a break
  double windup_ratio = 2.0;     ///< a command beyond this times the firmware's cap is wound up
  double windup_share = 0.05;    ///< ... and the run is flagged when above it this share of periods

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(lost_Lh_e_m, {.key = "lost_Lh_e_m",
                            .unit = "m",
                            .rule = Rule::kPositive,
                            .doc = "the true |Lh_e| above which a run counts towards lost"}));
    a.Visit(F(lost_Lh_d_ratio,
              {.key = "lost_Lh_d_ratio",
               .rule = Rule::kPositive,
               .doc = "|Lh_e| above this times formation.Lh_d counts towards lost as well "
                      "(the lower of the two thresholds applies)"}));
    a.Visit(F(lost_after_s, {.key = "lost_after_s",
                             .unit = "s",
                             .rule = Rule::kNonNegative,
                             .doc = "how long it must stay above for the run to be lost"}));
    a.Visit(F(windup_ratio,
              {.key = "windup_ratio",
               .rule = Rule::kIn,
               .lo = 1.0,
               .hi = 1e6,
               .doc = "a command beyond this times the firmware's cap (TransVelMax, RotVelMax) "
                      "counts as wound up"}));
    a.Visit(F(windup_share,
              {.key = "windup_share",
               .rule = Rule::kIn,
               .lo = 0.0,
               .hi = 1.0,
               .doc = "a run whose commands are wound up in more than this share of its periods "
                      "gets the warning `wound_up`"}));
  }
};

struct OutputSpec {
  std::filesystem::path dir;  ///< output directory (absolute when given in the file)

  template <typename Archive>
  void Serialize(Archive& a) {
    a.Visit(schema::F(dir, {.key = "dir",
                            .doc = "relative to the scenario file's folder",
                            .type = "path",
                            .fallback = "none",
                            .read_by = schema::ReadBy::kOwnCode}));
  }
};

struct Scenario {
  std::filesystem::path file;  ///< the scenario file it was loaded from
  std::string name;            ///< required, [A-Za-z0-9_.-]+
  double duration_s = 0.0;     ///< required, > 0
  std::uint64_t seed = 0;      ///< randomness of the run
  /// plant step rate; period_s a whole number of steps (the loader gives a file that names
  /// none its backend's, DefaultPhysicsRateHz)
  double physics_rate_hz = kDefaultPhysicsRateHz;
  double divergence_Lh_e_m = 50;  ///< |Lh_e| beyond this ends the run as diverged
  RunLimits limits;               ///< when the robot counts as lost
  RobotSpec robot;
  ReferenceSpec reference;
  FormationConfig formation;
  ControllerConfig controller;
  std::optional<PythonLawSpec> python_law;             ///< controller.python, when the file has it
  std::optional<PluginLawSpec> plugin_law;             ///< controller.plugin, when the file has it
  FeedbackSource feedback = FeedbackSource::kDefault;  ///< controller.feedback
  double odometry_gyro_weight = 1.0;  ///< controller.odometry.gyro_weight, in [0, 1]
  MetricsConfig metrics;
  std::vector<DisturbanceSpec> disturbances;  ///< in file order
  ParameterErrors parameter_errors;
  OutputSpec output;
  std::optional<SnapshotSpec> snapshots;  ///< none: no snapshots

  /// The scenario file's keys (docs/scenario.md's key table is written from this).
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need, schema::ReadBy;
    a.Visit(F(name, {.key = "name",
                     .doc = "`[A-Za-z0-9_.-]+`",
                     .type = "string",
                     .need = Need::kRequired,
                     .read_by = ReadBy::kOwnCode}));
    a.Visit(
        F(duration_s,
          {.key = "duration_s", .unit = "s", .rule = Rule::kPositive, .need = Need::kRequired}));
    a.Visit(F(seed, {.key = "seed",
                     .doc = "0 .. 2^64-1, decimal: the draws of the run (noise, random "
                            "disturbances)",
                     .type = "whole number",
                     .read_by = ReadBy::kOwnCode}));
    a.Visit(F(physics_rate_hz,
              {.key = "physics_rate_hz",
               .unit = "Hz",
               .rule = Rule::kIn,
               .lo = 1,
               .hi = 1e5,
               .doc = "each backend's default is the convergence study's cheapest rate "
                      "within a study's tolerance (2000 where the controller's period is not a "
                      "whole number of its steps); "
                      "`controller.period_s * physics_rate_hz` must be a whole number >= 1 "
                      "(within 1e-9 relative); refused on `arcos` (a real robot keeps its own "
                      "time)",
               .fallback = "the backend's: "
                           "[physics_convergence.md](physics_convergence.md#each-backends-default)",
               .backends = schema::Backends::Simulated(),
               .refused_why = "a real robot keeps its own time"}));
    a.Visit(F(divergence_Lh_e_m, {.key = "divergence_Lh_e_m",
                                  .unit = "m",
                                  .rule = Rule::kPositive,
                                  .doc = "the run ends as diverged beyond it"}));
    a.Visit(F(limits, {.key = "limits"}));
    a.Visit(F(robot, {.key = "robot", .need = Need::kRequired, .read_by = ReadBy::kOwnReader}));
    a.Visit(
        F(reference, {.key = "reference", .need = Need::kRequired, .read_by = ReadBy::kOwnReader}));
    a.Visit(F(formation, {.key = "formation"}));
    a.Section({.key = "controller", .need = Need::kRequired}, [&](auto& c) {
      controller.Serialize(c);
      c.Visit(F(python_law, {.key = "python",
                             .doc = "the law of `type: python`, a class in a Python file "
                                    "([python_laws.md](python_laws.md)); kept, unused, with "
                                    "another type (a study's `controllers` list picks)",
                             .fallback = "none",
                             .read_by = ReadBy::kOwnReader}));
      c.Visit(F(plugin_law, {.key = "plugin",
                             .doc = "the law of `type: plugin`, built out of tree against the "
                                    "installed package ([plugin_laws.md](plugin_laws.md)); kept, "
                                    "unused, with another type",
                             .fallback = "none",
                             .read_by = ReadBy::kOwnReader}));
      c.Visit(F(feedback, {.key = "feedback",
                           .doc = "the pose the controller is given; `odometry` refused on "
                                  "`arcos` (no encoder ticks: the robot reports its pose). "
                                  "`none`: open loop, for identification: each period sends the "
                                  "reference's own v_d, w_d (a `velocity_profile` of steps, a "
                                  "`multisine`), the controller is not run and the run is never "
                                  "`lost` or `diverged` (docs/identify.md)",
                           .type = "`odometry` | `ground_truth` | `none`",
                           .fallback = "odometry on a physics engine, ground truth on "
                                       "`kinematic`, the reported pose on `arcos`",
                           .read_by = ReadBy::kOwnCode}));
      c.Section(
          {.key = "odometry",
           .backends = schema::Backends::Simulated(),
           .refused_why = "a real robot's pose is its own odometry"},
          [&](auto& o) {
            o.Visit(F(odometry_gyro_weight,
                      {.key = "gyro_weight",
                       .rule = Rule::kIn,
                       .lo = 0,
                       .hi = 1,
                       .doc = "share of each heading increment taken from the gyro (0: encoders "
                              "only); refused on `arcos`",
                       .read_by = ReadBy::kOwnCode}));
          });
    });
    a.Visit(F(metrics, {.key = "metrics"}));
    a.Visit(F(output, {.key = "output", .read_by = ReadBy::kOwnReader}));
    a.Visit(F(disturbances, {.key = "disturbances",
                             .doc = "scheduled disturbances: [disturbances.md](disturbances.md)",
                             .type = "list of maps",
                             .fallback = "none",
                             .read_by = ReadBy::kOwnCode,
                             .backends = schema::Backends::Simulated(),
                             .refused_why = "nothing is injected into a real robot"}));
    a.Visit(F(parameter_errors, {.key = "parameter_errors",
                                 .doc = "the plant against what the controller believes: "
                                        "[disturbances.md](disturbances.md)",
                                 .type = "map",
                                 .fallback = "none",
                                 .read_by = ReadBy::kOwnCode,
                                 .backends = schema::Backends::Simulated(),
                                 .refused_why = "nothing is injected into a real robot"}));
    a.Visit(F(snapshots, {.key = "snapshots", .read_by = ReadBy::kOwnReader}));
  }
};

/// The physics rate a scenario gets when it names none: its backend's (BackendTraits'
/// default_rate_hz, from the convergence study, tools/physics_convergence.py): for a plant
/// without contacts, the model's firmware cycle, 200 Hz on the Pioneer (the kinematic robot is
/// exact between the cycle's changes of the wheel speeds, the dynamic one within 0.001 mm of its
/// 4 kHz path). Where the controller's period is not a whole number of the backend's steps,
/// kDefaultPhysicsRateHz.
inline double DefaultPhysicsRateHz(const Scenario& s) {
  double rate_hz = TraitsOf(s.robot.backend).default_rate_hz;
  if (rate_hz == 0.0) {
    const double cycle_s = s.robot.firmware.limits.cycle_s;
    rate_hz = cycle_s > 0.0 ? 1.0 / cycle_s : kDefaultPhysicsRateHz;
    if (std::abs(rate_hz - std::round(rate_hz)) <= 1e-9 * rate_hz) rate_hz = std::round(rate_hz);
  }
  const double steps = s.controller.period_s * rate_hz;
  const bool whole = steps >= 1.0 - 1e-9 && std::abs(steps - std::round(steps)) <= 1e-9 * steps;
  return whole && rate_hz >= 1.0 ? rate_hz : kDefaultPhysicsRateHz;
}

/// Builds the reference trajectory of a loaded scenario.
std::unique_ptr<Reference> MakeReference(const ReferenceSpec& spec);

}  // namespace twistbench
