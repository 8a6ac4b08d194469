#pragma once
/// The helpers the disturbance types' readers share, strict, every problem reported at its
/// file:line:col as the loader reports the rest; and `DisturbanceContext`, what the loader tells
/// them of the rest of the scenario.

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "controller/types.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/scenario/disturbance.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench::yaml_read {

/// What the rest of the scenario says, for the checks that depend on it. An empty optional
/// means that value was invalid (already reported), so the checks on it are skipped.
struct DisturbanceContext {
  std::optional<BackendType> backend;  ///< robot.backend
  std::optional<double> duration_s;    ///< duration_s of the run
  std::optional<double> period_s;      ///< controller.period_s (its default when absent)
  RobotModel model;                    ///< the believed model (wheel radius, track, mass)
  double d_m = 0.2;                    ///< the believed controller.d_m
};

/// Reports `key` of the map, where it is written, with `message`.
void AtKey(const MapReader& map, std::string_view key, const std::string& message);

/// An optional angle, in degrees on input, into `out_rad` (radians).
void ReadDegrees(const MapReader& map, std::string_view key, double& out_rad);

/// `start_s` in [0, duration of the run), and `duration_s` > 0 when `with_duration`.
void ReadWindow(const MapReader& map, const DisturbanceContext& context, bool with_duration,
                DisturbanceSpec& spec);

/// A polygon [[x, y], ...] into `out`: at least 3 points, consecutive ones distinct, simple,
/// with an area of at least 1e-6 m^2.
void ReadPolygon(ErrorList& errors, const TreeNode& node, const std::string& path,
                 std::vector<Eigen::Vector2d>& out);

}  // namespace twistbench::yaml_read
