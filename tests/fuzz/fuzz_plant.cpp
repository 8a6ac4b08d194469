// Fuzz target: the plant a loaded scenario builds. Whatever the loader accepts (the model file,
// parameter errors, disturbances, physics keys) is built by its backend and run for the first
// 0.2 s of the closed loop, so no accepted scenario reaches an engine's or the plant's
// assertions. The input's format is fuzz_input.hpp's; the seeds are the bundled scenarios.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "sim/run/runner.hpp"
#include "sim/scenario/scenario.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twistbench::LoadResult loaded = twistbench::fuzz::LoadFuzzScenario(data, size);
  if (!loaded.scenario) return 0;
  twistbench::Scenario s = *loaded.scenario;
  // a real robot is not built; the rest runs briefly (the loop, not the path, is under test)
  if (!twistbench::IsSimulated(s.robot.backend)) return 0;
  // nor a law in Python (whose module the input may point at any file): the built-in STSMC
  // drives the plant instead
  if (s.controller.type == twistbench::kPythonLawType) s.controller.type = "stsmc";
  s.duration_s = std::min(s.duration_s, 0.2);
  s.metrics.transient_s = 0.0;
  (void)twistbench::RunScenario(s);
  return 0;
}
