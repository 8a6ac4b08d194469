// Fuzz target: the journal and shard reader behind `batch --resume` and `merge`, against the
// bundled cluster_smoke study (6 runs), unsharded and as shard 1 of 2.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/study/batch.hpp"
#include "sim/study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const twistbench::StudySpec study = [] {
    twistbench::StudyLoadResult loaded =
        twistbench::LoadStudy(TWISTBENCH_SOURCE_DIR "/scenarios/studies/cluster_smoke.yaml");
    if (!loaded.study) std::abort();
    return *loaded.study;
  }();
  static const std::vector<twistbench::RunSpec> runs = twistbench::EnumerateRuns(study);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (const auto& [index, count] : {std::pair{0, 1}, std::pair{1, 2}}) {
    std::map<int, std::string> rows;
    std::string why;
    (void)twistbench::ReadRows(study, runs, text, index, count, rows, why);
  }
  return 0;
}
