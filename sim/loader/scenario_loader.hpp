#pragma once
/// Strict YAML loading of scenarios: every problem of a file is collected and reported as
/// `file:LINE:COL: key.path: what is wrong (got X)`; nothing is returned unless all is valid.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/config/config_tree.hpp"
#include "sim/loader/yaml_tree.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// Outcome of loading: a scenario, or the list of every error found.
struct LoadResult {
  std::optional<Scenario> scenario;  ///< set only when errors is empty
  std::vector<ConfigError> errors;
  std::string effective_yaml;  ///< the scenario after overrides, its omitted numbers stated
                               ///< (for the record: docs/scenario.md, Overrides)
};

/// docs/scenario.md's key table (`twistbench schema --markdown scenario`), written from the
/// structs' `Serialize` (controller/schema_field.hpp).
std::string ScenarioKeysMarkdown();

/// The model file's key table (`twistbench schema --markdown model`).
std::string ModelKeysMarkdown();

/// docs/disturbances.md's section on each type (`twistbench schema --markdown disturbances`):
/// what it does and its keys' table, from its kind and its struct's `Serialize`.
std::string DisturbanceKeysMarkdown();

/// Loads and validates `file`. `overrides` are "key.path=value" strings (from --set), applied
/// before validation and validated the same way. Relative paths inside the file are resolved
/// against the file's folder.
LoadResult LoadScenario(const std::filesystem::path& file,
                        const std::vector<std::string>& overrides = {});

/// Same, from text; `file` names it in messages and anchors relative paths.
LoadResult LoadScenarioFromString(std::string_view yaml, const std::filesystem::path& file,
                                  const std::vector<std::string>& overrides = {});

}  // namespace twistbench

// What the study, the suites and the tunes (sim/study) read through the loader: a YAML file as a
// tree, and scenarios with overrides placed where a file wrote them.
namespace twistbench::yaml_read {

/// a YAML file as a tree; an unreadable or malformed file is reported at its 1:1 or parse mark
std::optional<TreeNode> LoadYamlFile(const std::filesystem::path& file, ErrorList& errors);

/// LoadScenarioFromString with overrides written in a file rather than on the command line (a
/// study's sweep values, sampled values and controllers): what is wrong with one is reported
/// where it was written. `LoadScenarioFromString(yaml, file, overrides)` is this with override i
/// placed at "--set", line i + 1.
LoadResult LoadScenarioWithPlacedOverrides(std::string_view yaml, const std::filesystem::path& file,
                                           const std::vector<PlacedOverride>& overrides);

/// A robot model file as read and parsed once.
struct ParsedModel {
  std::optional<TreeNode> tree;     ///< nullopt when unreadable or malformed
  std::string why;                  ///< when unreadable: why ("no such file")
  std::vector<ConfigError> errors;  ///< what parsing it reported
};

/// Model files by path, for many loads that name the same few (a study's runs). Not
/// thread-safe: one per loop.
using ModelCache = std::map<std::string, ParsedModel, std::less<>>;

/// LoadScenarioWithPlacedOverrides of a scenario already parsed without error (`tree`, parsed
/// from `file`), each model file parsed once through `models`; for checking many variants of a
/// scenario quickly (a study's runs): no effective_yaml.
LoadResult CheckParsedScenario(TreeNode tree, const std::filesystem::path& file,
                               const std::vector<PlacedOverride>& overrides, ModelCache& models);

}  // namespace twistbench::yaml_read
