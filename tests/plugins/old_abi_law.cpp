// A test plugin built for another version of the law ABI: twistbench must refuse it before it
// reads its table.
#include <cstdint>

extern "C" __attribute__((visibility("default"))) std::uint32_t twistbench_law_abi_version() {
  return 99;
}
extern "C" __attribute__((visibility("default"))) const void* twistbench_law_table() {
  return nullptr;
}
