#include "sim/laws/external_law.hpp"

#include "controller/check.hpp"
#include "sim/laws/plugin_law.hpp"
#include "sim/laws/python_law.hpp"

namespace twistbench {

std::unique_ptr<ControlLaw> MakeExternalLaw(const Scenario& scenario) {
  // the loader's: each type needs its map
  if (scenario.controller.type == kPythonLawType) {
    TB_DEMAND(scenario.python_law.has_value());
    return MakePythonLaw(*scenario.python_law);
  }
  if (scenario.controller.type == kPluginLawType) {
    TB_DEMAND(scenario.plugin_law.has_value());
    return MakePluginLaw(*scenario.plugin_law);
  }
  return nullptr;
}

}  // namespace twistbench
