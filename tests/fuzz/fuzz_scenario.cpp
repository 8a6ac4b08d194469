// Fuzz target: the YAML tree, --set overrides and the scenario loader, then the reference the
// loaded scenario plans (the planner sees only what validation let through). The input's format
// is fuzz_input.hpp's.
#include <cstddef>
#include <cstdint>

#include "sim/scenario/scenario.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const twistbench::LoadResult loaded = twistbench::fuzz::LoadFuzzScenario(data, size);
  if (!loaded.scenario) return 0;
  const twistbench::Scenario& s = *loaded.scenario;
  const auto reference = twistbench::MakeReference(s.reference);
  for (const double t : {0.0, 0.5 * s.duration_s, s.duration_s}) (void)reference->Sample(t);
  return 0;
}
