// Fuzz target: the YAML tree, --set overrides and the scenario loader, then the reference the
// loaded scenario plans (the planner sees only what validation let through). An input whose
// first lines start with "--set " carries overrides, one per line; the rest is the scenario.
// The scenario is named as if it sat in scenarios/, so the bundled relative paths resolve.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario/scenario.hpp"
#include "sim/scenario/scenario_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  constexpr std::string_view kSet = "--set ";
  while (text.substr(0, kSet.size()) == kSet) {
    const std::size_t end = text.find('\n');
    overrides.emplace_back(text.substr(
        kSet.size(), end == std::string_view::npos ? std::string_view::npos : end - kSet.size()));
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
  }
  const twistbench::LoadResult loaded = twistbench::LoadScenarioFromString(
      text, TWISTBENCH_SOURCE_DIR "/scenarios/fuzz_input.yaml", overrides);
  if (!loaded.scenario) {
    for (const twistbench::ConfigError& e : loaded.errors) (void)e.Format();
    return 0;
  }
  const twistbench::Scenario& s = *loaded.scenario;
  const auto reference = twistbench::MakeReference(s.reference);
  for (const double t : {0.0, 0.5 * s.duration_s, s.duration_s}) (void)reference->Sample(t);
  return 0;
}
