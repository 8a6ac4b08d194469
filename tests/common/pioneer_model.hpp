#pragma once
// The bundled Pioneer 3-DX model for physics tests, and how they print what they measured.

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "sim/loader/scenario_loader.hpp"

namespace twistbench::testing {

/// models/pioneer3dx.yaml, loaded through a minimal scenario; any error fails the test.
inline RobotModel PioneerModel() {
  LoadResult r = LoadScenarioFromString(
      "name: m\nduration_s: 1\nrobot: {backend: bullet, model: ../models/pioneer3dx.yaml}\n"
      "reference: {type: velocity_profile, knots: [[0, 0, 0]]}\ncontroller: {type: stsmc}\n",
      std::string(TWISTBENCH_SOURCE_DIR) + "/scenarios/inline.yaml");
  for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
  return r.scenario->robot.model;
}

/// Prints a measured figure beside the test's verdict, so the margins can be read off a run.
inline void Measured(const char* what, double value) {
  std::printf("[ measured ] %s = %.6g\n", what, value);
}

}  // namespace twistbench::testing
