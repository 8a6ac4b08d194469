#pragma once
/// Internal to sim/loader: strict loading of a scenario's `disturbances:` list and
/// `parameter_errors:` map (docs/disturbances.md), called by the scenario loader once the robot,
/// the duration and the controller are read.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "sim/disturbances/reading.hpp"
#include "sim/loader/yaml_tree.hpp"
#include "sim/scenario/disturbance.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench::yaml_read {

/// 64-bit FNV-1a hash of `text`.
std::uint64_t Fnv1a64(std::string_view text);

/// Reads `disturbances:` (a list of maps, each with a `type`) into `out`, in file order.
void ReadDisturbances(const TreeNode& node, const DisturbanceContext& context, ErrorList& errors,
                      std::vector<DisturbanceSpec>& out);

/// Reads `parameter_errors:` (a map of parameter name to {relative} or {absolute_<unit>}).
void ReadParameterErrors(const TreeNode& node, const DisturbanceContext& context, ErrorList& errors,
                         ParameterErrors& out);

}  // namespace twistbench::yaml_read
