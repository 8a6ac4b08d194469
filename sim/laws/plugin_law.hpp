#pragma once
/// A control law built out of tree (`controller.type: plugin`): a shared library of the ABI of
/// law_plugin.hpp, loaded once per process and kept loaded, its law made for each run in
/// twistbench's own process (a plugin's laws must not share state between objects: runs on
/// every core make theirs at once).

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controller/control_law.hpp"
#include "sim/laws/law_plugin.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// The plugin's table, loaded at most once per library: nullptr with `why` (one line) when
/// the library does not load or is not a plugin of this ABI. Thread-safe.
const twistbench_law_plugin* LoadLawPlugin(const std::filesystem::path& library, std::string& why);

/// Where a plugin named without a / is looked for: the folders of $TWISTBENCH_PLUGIN_PATH
/// (colon-separated), then twistbench's own: lib/twistbench/laws (CMAKE_INSTALL_LIBDIR's)
/// under the parent of the folder of the binary that holds this code (build/ for
/// build/tools/twistbench, a test or build/python's module; the prefix when installed).
std::vector<std::filesystem::path> LawPluginSearchPath();

/// `name`.so in the first folder of LawPluginSearchPath() that has it, or nullopt.
std::optional<std::filesystem::path> FindLawPlugin(const std::string& name);

/// Loads the plugin and makes its law from spec.params_json. Throws ControlLawError.
std::unique_ptr<ControlLaw> MakePluginLaw(const PluginLawSpec& spec);

/// LawInput flattened as the ABI and the Python host take it.
twistbench_law_input FlatLawInput(const LawInput& in);

}  // namespace twistbench
