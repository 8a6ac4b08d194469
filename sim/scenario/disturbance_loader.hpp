#pragma once
/// Internal to sim/scenario: strict loading of a scenario's `disturbances:` list and
/// `parameter_errors:` map (docs/disturbances.md), called by the scenario loader once the robot,
/// the duration and the controller are read.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "sim/scenario/disturbance.hpp"
#include "sim/scenario/scenario.hpp"
#include "sim/scenario/yaml_tree.hpp"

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

/// 64-bit FNV-1a hash of `text`.
std::uint64_t Fnv1a64(std::string_view text);

/// Reads `disturbances:` (a list of maps, each with a `type`) into `out`, in file order.
void ReadDisturbances(const TreeNode& node, const DisturbanceContext& context, ErrorList& errors,
                      std::vector<DisturbanceSpec>& out);

/// Reads `parameter_errors:` (a map of parameter name to {relative} or {absolute_<unit>}).
void ReadParameterErrors(const TreeNode& node, const DisturbanceContext& context, ErrorList& errors,
                         ParameterErrors& out);

}  // namespace twistbench::yaml_read
