// Fuzz target: the reference-table CSV reader (reference.file).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "sim/loader/reference_csv.hpp"
#include "sim/loader/yaml_tree.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  twistbench::yaml_read::ErrorList errors;
  (void)twistbench::yaml_read::ReadReferenceCsv(
      std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv", errors);
  for (const twistbench::ConfigError& e : errors.errors()) (void)e.Format();
  return 0;
}
