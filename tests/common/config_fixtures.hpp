#pragma once
// Test helpers for configuration errors: inline fixtures named as files of tests/data (so a
// relative `../../models/pioneer3dx.yaml` resolves) and whole-message comparisons.

#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "controller/control_law.hpp"
#include "sim/loader/scenario_loader.hpp"

namespace twistbench::testing {

inline const std::string kSourceDir = TWISTBENCH_SOURCE_DIR;
inline const std::string kData = kSourceDir + "/tests/data";
/// The name inline fixtures are given: a file in tests/data.
inline const std::string kInlineFile = kData + "/inline.yaml";

/// "kInlineFile:line:col: rest"
inline std::string At(int line, int column, std::string_view rest) {
  return kInlineFile + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " +
         std::string(rest);
}

/// A scenario text loaded as if it were a file in scenarios/ (so `../models/...` resolves); any
/// error fails the calling test.
inline Scenario LoadAsBundledScenario(const std::string& yaml,
                                      const std::vector<std::string>& overrides = {}) {
  LoadResult r =
      LoadScenarioFromString(yaml, kSourceDir + "/scenarios/test_inline.yaml", overrides);
  for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
  return r.scenario.value();
}

/// One entry of `disturbances:`, written as a scenario file writes it (`{type: force, ...}`),
/// read by the loader on the bullet backend in a 60 s run with a 0.1 s period, at `index` of its
/// list (a type's values are its file's own struct: the loader is how a test makes them); any
/// error fails the calling test.
inline DisturbanceSpec Disturbance(std::string_view entry, int index = 0) {
  Scenario sc = LoadAsBundledScenario(
      "name: entry\nduration_s: 60\n"
      "robot: {backend: bullet, model: ../models/pioneer3dx.yaml}\n"
      "reference: {type: waypoints, waypoints_m: [[0, 0], [1, 0]]}\n"
      "controller: {type: stsmc}\n"
      "disturbances:\n  - " +
      std::string(entry) + "\n");
  DisturbanceSpec spec = sc.disturbances.at(0);
  spec.index = index;
  return spec;
}

/// Every backend's name, or every control law's, as "must be one of" lists them: from their
/// tables, so that a new backend or law changes no expected message.
inline std::string BackendChoices() {
  std::string names;
  for (const BackendTraits& t : kBackendTraits) {
    names += (names.empty() ? "" : ", ") + std::string(t.name);
  }
  return names;
}
inline std::string LawChoices() {
  std::string names;
  for (const ControlLawInfo& law : ControlLaws()) {
    names += (names.empty() ? "" : ", ") + std::string(law.name);
  }
  return names + ", " + std::string(kPythonLawType) + ", " + std::string(kPluginLawType);
}

/// Every error of a load, formatted.
inline std::vector<std::string> Messages(const LoadResult& result) {
  std::vector<std::string> messages;
  for (const ConfigError& error : result.errors) messages.push_back(error.Format());
  return messages;
}

/// The errors of a short kinematic scenario (kInlineFile) whose controller map is `controller`,
/// its lines at two spaces' indent from line 6: "  type: python\n  python: {...}\n".
inline std::vector<std::string> ControllerMessages(const std::string& controller) {
  return Messages(
      LoadScenarioFromString("name: t\nduration_s: 5\n"
                             "robot: {backend: kinematic, model: ../../models/pioneer3dx.yaml}\n"
                             "reference: {type: waypoints, waypoints_m: [[0, 0], [1, 0]]}\n"
                             "controller:\n" +
                                 controller,
                             kInlineFile));
}

}  // namespace twistbench::testing
