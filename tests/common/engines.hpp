#pragma once
// The physics engines of the backends' table (each sim/<name>/ whose words say `engine`): the
// engine tests run on each, built through its folder's factory, so a new engine is tested with
// no line of its own.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/hal/backend_factory.hpp"
#include "sim/plant/plant_config.hpp"
#include "sim/run/runner.hpp"

namespace twistbench::testing {

inline std::vector<BackendType> Engines() {
  std::vector<BackendType> engines;
  for (const BackendTraits& traits : kBackendTraits) {
    if (IsPhysicsEngine(traits.type)) engines.push_back(traits.type);
  }
  return engines;
}

inline std::string EngineName(const ::testing::TestParamInfo<BackendType>& info) {
  return BackendName(info.param);
}

/// The engine's robot from `config`, its own settings at their defaults.
inline MadeRobot MakeEngine(BackendType engine, const PlantConfig& config) {
  const BackendFactory& factory = FactoryOf(engine);
  EXPECT_NE(factory.make_engine, nullptr) << BackendName(engine) << " is an engine";
  if (factory.make_engine == nullptr) return {};
  return factory.make_engine(config);
}

}  // namespace twistbench::testing
