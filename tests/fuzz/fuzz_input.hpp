#pragma once
// The scenario fuzz targets' input: lines starting with "--set " at the top carry overrides, one
// per line; the rest is the scenario, named as if it sat in scenarios/ so that the bundled
// relative paths resolve.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "sim/loader/scenario_loader.hpp"

namespace twistbench::fuzz {

inline LoadResult LoadFuzzScenario(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  constexpr std::string_view kSet = "--set ";
  while (text.substr(0, kSet.size()) == kSet) {
    const std::size_t end = text.find('\n');
    overrides.emplace_back(text.substr(
        kSet.size(), end == std::string_view::npos ? std::string_view::npos : end - kSet.size()));
    text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
  }
  LoadResult loaded =
      LoadScenarioFromString(text, TWISTBENCH_SOURCE_DIR "/scenarios/fuzz_input.yaml", overrides);
  for (const ConfigError& e : loaded.errors) (void)e.Format();
  return loaded;
}

}  // namespace twistbench::fuzz
