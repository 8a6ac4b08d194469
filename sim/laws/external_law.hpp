#pragma once
/// The laws from outside the build, made from a scenario: a class in a Python file
/// (python_law.hpp) or a plugin built out of tree (plugin_law.hpp).

#include <memory>

#include "controller/control_law.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// The scenario's law when it comes from outside (`python`, `plugin`), else nullptr:
/// TrackingController makes a built-in law itself. Throws ControlLawError.
std::unique_ptr<ControlLaw> MakeExternalLaw(const Scenario& scenario);

}  // namespace twistbench
