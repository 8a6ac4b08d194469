#pragma once
/// A scenario as plain structs, SI units and radians, paths absolute. Produced by
/// LoadScenario() (sim/scenario/scenario_loader.hpp) after full validation.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/error_model.hpp"
#include "controller/metrics.hpp"
#include "controller/reference.hpp"
#include "controller/tracking_controller.hpp"
#include "controller/types.hpp"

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
};

enum class BackendType { kKinematic };

struct RobotSpec {
  BackendType backend = BackendType::kKinematic;
  std::filesystem::path model_file;  ///< absolute path of the model YAML
  RobotModel model;                  ///< loaded from model_file
  Pose2 initial_pose;                ///< pose of the robot (axle centre) at t = 0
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

struct OutputSpec {
  std::filesystem::path dir;  ///< output directory (absolute when given in the file)
};

struct Scenario {
  std::filesystem::path file;     ///< the scenario file it was loaded from
  std::string name;               ///< required, [A-Za-z0-9_.-]+
  double duration_s = 0.0;        ///< required, > 0
  std::uint64_t seed = 0;         ///< randomness of the run
  double physics_rate_hz = 1000;  ///< plant step rate; period_s must be a whole number of steps
  double divergence_Lh_e_m = 50;  ///< |Lh_e| beyond this ends the run as diverged
  RobotSpec robot;
  ReferenceSpec reference;
  FormationConfig formation;
  ControllerConfig controller;
  MetricsConfig metrics;
  OutputSpec output;
};

/// Builds the reference trajectory of a loaded scenario.
std::unique_ptr<Reference> MakeReference(const ReferenceSpec& spec);

}  // namespace twistbench
