#pragma once
/// The registry of disturbance types: what each type is (its YAML name, keys and reader) and the
/// hooks through which it acts (activity, command path, sensor path, physics, drawing). One type
/// is one file under sim/disturbances/, which fills one `DisturbanceKind`; the loader,
/// the disturbed robot, the Bullet robot, the runner, the recorder and the snapshots dispatch on
/// it and name no type. Physics hooks act through `DisturbancePhysics`, the primitives the Bullet
/// robot offers (docs/extending.md).

#include <array>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "controller/schema_field.hpp"
#include "controller/types.hpp"
#include "sim/scenario/disturbance.hpp"

namespace twistbench {

namespace yaml_read {
class MapReader;
struct DisturbanceContext;
}  // namespace yaml_read

/// One of an entry's own values: its key and its numbers as held (SI units, radians for a `_deg`
/// key; an enum as its underlying value, a polygon as x0, y0, x1, ...).
struct NamedValue {
  std::string_view name;
  std::vector<double> numbers;
};

/// Which window keys a type has and who reads them.
enum class WindowKeys {
  kTimed,      ///< `start_s` and `duration_s`, read by the loader before the type's own keys
  kTerrain,    ///< none: static geometry, there (and active) for the whole run
  kByProfile,  ///< read by the type's own reader (force, torque: they depend on the profile)
};

/// What the command-path hooks decide about one command.
struct CommandFate {
  double delay_s = 0.0;  ///< extra delay before it reaches the robot
  bool dropped = false;  ///< it never reaches the robot
};

/// The style of a region drawn on the floor of a snapshot.
enum class RegionStyle { kSlippery, kGrippy, kSlope };

/// The static things a type draws in a snapshot (plain data; sim/outputs picks the colours).
struct TerrainMarks {
  /// A flat polygon on the floor.
  struct Region {
    std::vector<Eigen::Vector2d> polygon_m;  ///< world frame
    RegionStyle style = RegionStyle::kSlope;
  };
  /// A box standing on the floor.
  struct Box {
    Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();  ///< world frame, on the floor
    Eigen::Vector3d size_m = Eigen::Vector3d::Zero();    ///< length (along yaw), width, height
    double yaw_rad = 0.0;
  };
  std::vector<Region> regions;
  std::vector<Box> obstacles;
};

/// A push drawn in a snapshot: an arrow towards a point of the robot.
struct PushMark {
  Eigen::Vector3d direction_W = Eigen::Vector3d::Zero();  ///< not normalised; zero: nothing drawn
  Eigen::Vector3d point_R = Eigen::Vector3d::Zero();      ///< point of application, robot frame
};

/// Faults of one drive train over a physics step, as the actuator types' physics hooks set them
/// (read by the drive train, sim/plant/drive_train.hpp).
struct DriveFaults {
  double current_scale = 1.0;  ///< factor on the driver's current (torque) limit
  bool failed = false;         ///< the motor gives no torque: the wheel runs free
  double dead_zone_v = 0.0;    ///< |voltage| below this gives no current
  double backlash_rad = 0.0;   ///< total gear play at the wheel
};

/// A payload: a mass held at a point of the chassis (R frame).
struct PayloadMass {
  double mass_kg = 0.0;
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
};

/// An entry's own physics state, kept by the backend from step to step.
struct PhysicsState {
  std::mt19937_64 rng;                                 ///< the entry's random stream
  Eigen::Vector3d filtered = Eigen::Vector3d::Zero();  ///< random profile's low-pass state
  bool fired = false;                                  ///< impulse applied
};

/// The simulated robot as one entry's physics hooks see it: the primitives a physics
/// disturbance is made of. Implemented by the Bullet robot (sim/bullet/bullet_robot.cpp), bound
/// to the entry; no Bullet type shows here. Frames: W the world, R the robot (the axle centre on
/// the floor, x forward, z up).
class DisturbancePhysics {
 public:
  virtual ~DisturbancePhysics() = default;
  /// The physics step, s.
  virtual double dt_s() const = 0;
  /// Applies `vector` to the chassis at `point_R`: a force (N) over this step, or an impulse
  /// (N s) when `impulse`; `vector` is in W, or in the chassis frame when `frame` is kBody.
  virtual void PushChassis(const Eigen::Vector3d& vector, DisturbanceFrame frame,
                           const Eigen::Vector3d& point_R, bool impulse) = 0;
  /// Applies `vector` to the chassis as a torque (N m) over this step, or an angular impulse
  /// (N m s) when `impulse`; in W, or in the chassis frame when `frame` is kBody.
  virtual void TwistChassis(const Eigen::Vector3d& vector, DisturbanceFrame frame,
                            bool impulse) = 0;
  /// The world x, y of a part's centre: 0 the right wheel, 1 the left wheel, 2 the caster.
  virtual Eigen::Vector2d PartXY(int part) const = 0;
  /// A part's friction over this step (along its rolling direction, along the axle), instead
  /// of the model's.
  virtual void SetFriction(int part, double friction, double lateral) = 0;
  /// The faults of a wheel's drive train over this step (0 right, 1 left).
  virtual DriveFaults& Faults(int wheel) = 0;
  /// Fixes the entry's payload (its kind's `payload`) to the chassis, or takes it off.
  virtual void HoldPayload(bool on) = 0;
  /// Adds a static box of `size_m` (length along the heading, width, height) standing on the
  /// floor, centred at `pose` (friction 1, like the floor).
  virtual void AddStaticBox(const Pose2& pose, const Eigen::Vector3d& size_m) = 0;
  /// Adds a static convex hull of `points_m`, given in the frame on the floor at `pose`.
  virtual void AddStaticHull(const Pose2& pose, const std::vector<Eigen::Vector3d>& points_m) = 0;
};

/// One disturbance type. Every hook may be null: the type does not act on that path. The
/// hooks of the command and sensor paths are called only while the entry is in its window
/// (`DisturbanceSpec::InWindow`), with the entry's own random stream.
struct DisturbanceKind {
  DisturbanceType type = DisturbanceType::kForce;
  const char* name = "";      ///< as written in YAML, `type: <name>`
  bool physics_only = false;  ///< acts on the physics: needs a physics engine
  WindowKeys window = WindowKeys::kTimed;
  bool wheel = false;      ///< has the `wheel` key (right, left, both; read before its own keys)
  const char* doc = "";    ///< what it does, one or two sentences (docs/disturbances.md)
  const char* rules = "";  ///< the rules between its keys, beyond each key's own ("": none)

  /// Its own keys, as its struct's `Serialize` declares them (`SchemaOf<T>`, null: none); with
  /// the window's and `wheel` they are `DisturbanceKeys`.
  std::vector<schema::Meta> (*schema)() = nullptr;
  /// Its keys' rows of docs/disturbances.md, those of type `only` (`KeyRowsOf<T>`, null: none).
  std::string (*key_rows)(std::string_view only) = nullptr;
  /// Reads the type's own keys into `spec.values`, the struct of its file (the window and
  /// `wheel` are read before, unless kByProfile): `ReadDeclared<T>` when the struct's
  /// declarations say all, else the type's reader. Null: a type without values of its own.
  void (*read)(const yaml_read::MapReader& map, const yaml_read::DisturbanceContext& context,
               DisturbanceSpec& spec) = nullptr;
  /// Its values by key (`DisturbanceValues`): `ValuesOf<T>` of its struct (null: none).
  std::vector<NamedValue> (*values)(const DisturbanceSpec& spec) = nullptr;
  /// True when the entry can have no effect (null: never).
  bool (*is_no_op)(const DisturbanceSpec& spec) = nullptr;
  /// True when the entry acts in the control period [t_s, t_s + period_s) (null: in its window
  /// at t_s; terrain: always).
  bool (*active)(const DisturbanceSpec& spec, double t_s, double period_s) = nullptr;

  /// Command path: draws what happens to a command written at t_s.
  void (*command)(const DisturbanceSpec& spec, double period_s, std::mt19937_64& rng,
                  CommandFate& fate) = nullptr;
  /// Command path: changes the (v, w) the robot holds at t_s.
  void (*twist)(const DisturbanceSpec& spec, double t_s, Twist2& twist) = nullptr;
  /// Sensor path: the factor on the counted increment of a selected wheel at a read.
  double (*count_factor)(const DisturbanceSpec& spec, std::mt19937_64& rng) = nullptr;
  /// Sensor path: changes the counted ticks of the selected wheels and the gyro rate at a read.
  void (*reading)(const DisturbanceSpec& spec, double t_s, std::mt19937_64& rng,
                  std::array<double, 2>& ticks, double& gyro_z_radps) = nullptr;
  /// Sensor path: the extra gyro angle integrated over a physics step of dt_s at t_s.
  double (*gyro_angle)(const DisturbanceSpec& spec, double t_s, double dt_s) = nullptr;

  /// Physics (engines): builds the entry's static bodies, once before the run.
  void (*build)(const DisturbanceSpec& spec, DisturbancePhysics& physics) = nullptr;
  /// Physics (engines): acts before each physics step at t_s, whatever the window (the hook
  /// checks it: an impulse fires once, a payload is taken off at its end).
  void (*physics)(const DisturbanceSpec& spec, double t_s, PhysicsState& state,
                  DisturbancePhysics& physics) = nullptr;

  /// Physics: the payload the entry holds while its physics hook says so (null: none). The
  /// backends build its body before the run.
  PayloadMass (*payload)(const DisturbanceSpec& spec) = nullptr;

  /// Drawing: the static marks of the entry; `wheel_friction` is the model's.
  void (*terrain_marks)(const DisturbanceSpec& spec, double wheel_friction,
                        TerrainMarks& marks) = nullptr;
  /// Drawing: the push of an active entry at t_s, the robot at `pose` (null: no arrow).
  PushMark (*push)(const DisturbanceSpec& spec, const Pose2& pose, double t_s) = nullptr;
};

/// `v` rotated by `theta_rad` about z (the drawing hooks and the snapshots).
Eigen::Vector2d Rotated(double theta_rad, const Eigen::Vector2d& v);

/// The name of a type as written in YAML ("force", "friction_patch", ...).
const char* DisturbanceTypeName(DisturbanceType type);

/// True for the types that act on the physics (refused on the kinematic backend).
bool IsPhysicsOnly(DisturbanceType type);

/// True when the entry can have no effect (zero magnitude): it never shows as active, so a zero
/// entry leaves the log byte-identical to none.
bool IsNoOp(const DisturbanceSpec& spec);

/// The entry's own values, as its type's reader set them, in its struct's order (what a type's
/// test checks, since its struct is its file's own).
std::vector<NamedValue> DisturbanceValues(const DisturbanceSpec& spec);

/// Every type, in the order of docs/disturbances.md (and of "must be one of" messages).
std::span<const DisturbanceKind* const> DisturbanceKinds();

/// The kind of `type`.
const DisturbanceKind& KindOf(DisturbanceType type);

/// Every key of an entry of `kind` besides `type` and `stream`, in order: its window's
/// (`start_s`, `duration_s`, unless terrain), `wheel` when it has one, then its struct's (a key
/// of another type, `only`, left out).
std::vector<std::string_view> DisturbanceKeys(const DisturbanceKind& kind);

/// Its struct's declared keys that belong to `kind` (not `only` another type).
std::vector<schema::Meta> OwnKeys(const DisturbanceKind& kind);

}  // namespace twistbench
