#pragma once
/// Strict YAML loading of scenarios: every problem of a file is collected and reported as
/// `file:LINE:COL: key.path: what is wrong (got X)`; nothing is returned unless all is valid.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// One problem found in an input file (scenario, model, CSV) or in a --set override.
struct ConfigError {
  std::string file;      ///< file as the user named it, or "--set" for a command-line override
  int line = 0;          ///< 1-based
  int column = 0;        ///< 1-based
  std::string key_path;  ///< e.g. "controller.k[2]"
  std::string message;   ///< what is wrong, ending in "(got X)" where a value was seen
  /// "file:line:col: key.path: message"
  std::string Format() const;
};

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
