#pragma once
// Test helpers for configuration errors: inline fixtures named as files of tests/data (so a
// relative `../../models/pioneer3dx.yaml` resolves) and whole-message comparisons.

#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "sim/scenario/scenario_loader.hpp"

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
  LoadResult r = LoadScenarioFromString(yaml, kSourceDir + "/scenarios/test_inline.yaml", overrides);
  for (const ConfigError& e : r.errors) ADD_FAILURE() << e.Format();
  return r.scenario.value();
}

/// Every error of a load, formatted.
inline std::vector<std::string> Messages(const LoadResult& result) {
  std::vector<std::string> messages;
  for (const ConfigError& error : result.errors) messages.push_back(error.Format());
  return messages;
}

}  // namespace twistbench::testing
