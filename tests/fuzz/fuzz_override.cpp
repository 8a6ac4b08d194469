// Fuzz target: Python's overrides as the module converts them (OverrideFromValue, the C++ half
// of `overrides={...}`), then applied to the paper's scenario by the loader. The input is a key
// (the first line), a kind byte (bool, integer digits, real, text) and the value (the rest; a
// real's 8 bytes). A value the converter accepts must reach the loader as one override: never
// "malformed", never a crash.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>

#include "sim/loader/scenario_loader.hpp"
#include "sim/loader/yaml_tree.hpp"

namespace {

const std::string& PaperScenario() {
  static const std::string text = [] {
    std::ifstream in(TWISTBENCH_SOURCE_DIR "/scenarios/paper_path.yaml");
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }();
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using twistbench::yaml_read::OverrideScalar;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = input.find('\n');
  const std::string_view key = input.substr(0, newline);
  std::string_view rest =
      newline == std::string_view::npos ? std::string_view() : input.substr(newline + 1);
  OverrideScalar value;
  const unsigned kind = rest.empty() ? 3U : static_cast<unsigned char>(rest[0]) % 4U;
  if (!rest.empty()) rest.remove_prefix(1);
  switch (kind) {
    case 0:
      value.kind = OverrideScalar::Kind::kBool;
      value.flag = !rest.empty() && (rest[0] & 1) != 0;
      break;
    case 1:
      value.kind = OverrideScalar::Kind::kInteger;
      value.text = std::string(rest);
      break;
    case 2:
      value.kind = OverrideScalar::Kind::kReal;
      if (rest.size() >= sizeof value.real)
        std::memcpy(&value.real, rest.data(), sizeof value.real);
      break;
    default:
      value.kind = OverrideScalar::Kind::kText;
      value.text = std::string(rest);
  }
  std::string why;
  const auto text = twistbench::yaml_read::OverrideFromValue(key, value, why);
  if (!text) return 0;
  const twistbench::LoadResult loaded = twistbench::LoadScenarioFromString(
      PaperScenario(), TWISTBENCH_SOURCE_DIR "/scenarios/fuzz_input.yaml", {*text});
  for (const twistbench::ConfigError& e : loaded.errors) {
    if (e.key_path.empty() && e.message.rfind("malformed", 0) == 0) __builtin_trap();
  }
  return 0;
}
