#pragma once
/// A scenario as plain structs, SI units and radians, paths absolute. Produced by
/// LoadScenario() (sim/scenario/scenario_loader.hpp) after full validation.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/error_model.hpp"
#include "controller/metrics.hpp"
#include "controller/reference.hpp"
#include "controller/tracking_controller.hpp"
#include "controller/types.hpp"
#include "sim/firmware/firmware_limits.hpp"
#include "sim/scenario/disturbance.hpp"

namespace twistbench {

/// Physical model of the robot (models/pioneer3dx.yaml, where each value's source is given).
/// Lengths along the robot's x axis are measured from the drive-axle centre, positive backwards
/// where the name says "behind".
struct RobotModel {
  std::string name;             ///< e.g. "pioneer3dx"
  DriveGeometry geometry;       ///< wheel radius and track
  double mass_kg = 9.0;         ///< total mass
  double max_wheel_speed_radps = 12.3;  ///< no-load top wheel speed
  double wheel_width_m = 0.045;         ///< drive-wheel tyre width
  double caster_wheel_radius_m = 0.0375;   ///< rear caster wheel radius
  double caster_swivel_behind_axle_m = 0.19;  ///< caster swivel axis behind the drive axle
  double caster_trail_m = 0.026;        ///< caster wheel centre behind its swivel axis
  double com_behind_axle_m = 0.06;      ///< centre of mass behind the drive axle
  double com_height_m = 0.16;           ///< centre of mass above the floor
  double body_length_m = 0.511;         ///< footprint length (bumpers included)
  double body_width_m = 0.381;          ///< body width (without the wheels)
  double body_height_m = 0.217;         ///< body height above the floor
  double encoder_ticks_per_wheel_rev = 76600;  ///< quadrature counts per wheel revolution

  // masses (the chassis gets mass_kg less the wheels and the caster)
  double wheel_mass_kg = 0.5;   ///< one drive wheel with its tyre
  double caster_mass_kg = 0.2;  ///< the caster wheel and fork

  // contact with the floor (dimensionless coefficients, floor coefficient 1)
  double wheel_friction = 0.9;           ///< drive tyre, along its rolling direction
  double wheel_lateral_friction = 0.9;   ///< drive tyre, along the axle
  double wheel_rolling_friction_m = 0.001;  ///< rolling-resistance lever arm of a drive wheel
  double caster_friction = 0.5;          ///< caster tyre
  double caster_rolling_friction_m = 0.001;  ///< rolling-resistance lever arm of the caster

  // drive train, per wheel: DC motor, gearbox and the firmware's velocity loop
  double gear_ratio = 38.3;                      ///< motor turns per wheel turn
  double battery_voltage_v = 12.0;               ///< supply, the limit of the motor voltage
  double motor_torque_constant_nm_per_a = 0.025; ///< k_t (= back-EMF constant in V s/rad)
  double motor_resistance_ohm = 2.3;             ///< winding resistance
  double motor_current_limit_a = 5.2;            ///< driver current limit
  double motor_rotor_inertia_kgm2 = 6e-6;        ///< rotor, seen at the wheel times gear_ratio^2
  double drive_viscous_friction_nm_per_radps = 0.005;  ///< at the wheel
  double drive_coulomb_friction_nm = 0.05;             ///< at the wheel
  double velocity_loop_kp_v_per_radps = 5.0;     ///< firmware PI, volts per wheel rad/s of error
  double velocity_loop_ki_v_per_rad = 50.0;      ///< firmware PI integral gain
  FirmwareLimits firmware;                       ///< the motion firmware's ramps and caps
};

enum class BackendType {
  kKinematic,
  kBullet,
  kMujoco,  ///< the same robot in MuJoCo, the second physics engine (docs/mujoco.md)
  kArcos,  ///< a robot (or MobileSim, or `twistbench serve`) over ARCOS: no simulated plant
};

/// The backend's name as written in `robot.backend`.
constexpr const char* BackendName(BackendType type) {
  switch (type) {
    case BackendType::kKinematic:
      return "kinematic";
    case BackendType::kBullet:
      return "bullet";
    case BackendType::kMujoco:
      return "mujoco";
    case BackendType::kArcos:
      return "arcos";
  }
  return "?";
}

/// A backend that simulates the robot's bodies and contacts (sensors, physics disturbances).
constexpr bool IsPhysicsEngine(BackendType type) {
  return type == BackendType::kBullet || type == BackendType::kMujoco;
}

/// How the arcos backend sends the wheel speeds.
enum class ArcosCommand {
  kVelRvel,  ///< VEL (1 mm/s) + RVEL (1 deg/s)
  kVel2,     ///< VEL2, each wheel in 20 mm/s steps
};

/// `robot.bullet:` settings of the Bullet world that change no physical parameter, only how
/// accurately it is solved (robot.backend: bullet; docs/bullet.md "Convergence").
struct BulletSpec {
  int solver_iterations = 10;  ///< sequential-impulse iterations per step, 1 .. 1000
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
};

/// Simulated sensor settings (the Bullet backend; the kinematic one is ideal).
struct SensorSpec {
  double gyro_rate_hz = 100.0;        ///< gyro sample rate (physics_rate_hz a whole multiple)
  double gyro_noise_std_radps = 0.0;  ///< white noise per sample
  double gyro_bias_radps = 0.0;       ///< constant bias

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(gyro_rate_hz, {.key = "gyro_rate_hz", .unit = "Hz", .rule = Rule::kPositive,
                             .doc = "gyro sample rate"}));
    a.Visit(F(gyro_noise_std_radps, {.key = "gyro_noise_std_radps", .unit = "rad/s",
                                     .rule = Rule::kNonNegative,
                                     .doc = "white noise per sample, standard deviation"}));
    a.Visit(F(gyro_bias_radps, {.key = "gyro_bias_radps", .unit = "rad/s", .doc = "constant bias"}));
  }
};

struct RobotSpec {
  BackendType backend = BackendType::kKinematic;
  std::filesystem::path model_file;  ///< absolute path of the model YAML
  RobotModel model;                  ///< loaded from model_file
  FirmwareSpec firmware;             ///< robot.firmware: the model's limits, overridden, or ideal
  SensorSpec sensors;
  Pose2 initial_pose;                ///< pose of the robot (axle centre) at t = 0
  ArcosSpec arcos;                   ///< robot.backend: arcos only
  BulletSpec bullet;                 ///< robot.backend: bullet only
};

enum class ReferenceType { kVelocityProfile, kWaypoints, kCsv };

struct ReferenceSpec {
  ReferenceType type = ReferenceType::kWaypoints;
  Pose2 initial_pose;                         ///< velocity_profile: start of the virtual robot
  std::vector<VelocityKnot> knots;            ///< velocity_profile
  std::vector<Eigen::Vector2d> waypoints_m;   ///< waypoints
  PlannerLimits limits;                       ///< waypoints
  std::filesystem::path file;                 ///< csv: absolute path
  std::vector<ReferenceSample> table;         ///< csv: the rows read from `file`
};

/// What the controller is given as the robot's pose.
enum class FeedbackSource {
  kDefault,      ///< ground truth on the kinematic backend, odometry on Bullet and MuJoCo
  kGroundTruth,  ///< the simulator's true pose (not possible on a real robot)
  kOdometry,     ///< encoders fused with the gyro (controller/odometry.hpp)
};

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
  int width_px = 1280;                                 ///< image width, 16 .. 8192
  int height_px = 720;                                 ///< image height, 16 .. 8192
};

/// `limits:` when a run has lost the robot. The formation keeps the robot Lh_d (0.3 m in the
/// paper) from the virtual robot; an |Lh_e| above lost_Lh_e_m, more than three times that
/// distance, held for lost_after_s (50 of the paper's periods, 2.5 m of reference travel at
/// 0.5 m/s) is no transient: the run ends as `lost` (docs/scenario.md).
struct RunLimits {
  double lost_Lh_e_m = 1.0;   ///< |Lh_e| above this counts towards lost
  double lost_after_s = 5.0;  ///< ... when it lasts this long without a break

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(lost_Lh_e_m, {.key = "lost_Lh_e_m", .unit = "m", .rule = Rule::kPositive,
                            .doc = "the true |Lh_e| above which a run counts towards lost"}));
    a.Visit(F(lost_after_s, {.key = "lost_after_s", .unit = "s", .rule = Rule::kNonNegative,
                             .doc = "how long it must stay above for the run to be lost"}));
  }
};

struct OutputSpec {
  std::filesystem::path dir;  ///< output directory (absolute when given in the file)
};

/// The physics step rate a scenario gets when it names none: the cheapest rate at which the
/// Bullet robot stays within the defaults' tolerance of its finest solve (3.5 mm RMS of the true
/// position, every metric within 2 % or 1 mm), measured by tools/physics_convergence.py
/// (docs/physics_convergence.md, docs/bullet.md); 1 kHz misses it.
inline constexpr double kDefaultPhysicsRateHz = 2000.0;

struct Scenario {
  std::filesystem::path file;     ///< the scenario file it was loaded from
  std::string name;               ///< required, [A-Za-z0-9_.-]+
  double duration_s = 0.0;        ///< required, > 0
  std::uint64_t seed = 0;         ///< randomness of the run
  double physics_rate_hz = kDefaultPhysicsRateHz;  ///< plant step rate; period_s a whole number of steps
  double divergence_Lh_e_m = 50;  ///< |Lh_e| beyond this ends the run as diverged
  RunLimits limits;               ///< when the robot counts as lost
  RobotSpec robot;
  ReferenceSpec reference;
  FormationConfig formation;
  ControllerConfig controller;
  FeedbackSource feedback = FeedbackSource::kDefault;  ///< controller.feedback
  double odometry_gyro_weight = 1.0;  ///< controller.odometry.gyro_weight, in [0, 1]
  MetricsConfig metrics;
  std::vector<DisturbanceSpec> disturbances;  ///< in file order
  ParameterErrors parameter_errors;
  OutputSpec output;
  std::optional<SnapshotSpec> snapshots;  ///< none: no snapshots
};

/// Builds the reference trajectory of a loaded scenario.
std::unique_ptr<Reference> MakeReference(const ReferenceSpec& spec);

}  // namespace twistbench
