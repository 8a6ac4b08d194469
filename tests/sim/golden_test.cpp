// The refactor guard: a hash of log.csv and metrics.json for every bundled scenario and for each
// controller on paper_path, against tests/data/golden_hashes.txt. A change that should not change
// behaviour must leave every hash as it is. The hashes are of this machine's floating point (one
// compiler, one CPU family: glibc picks libm variants by CPU); after a deliberate change of
// behaviour, or on another kind of machine, regenerate them with
//   TWISTBENCH_UPDATE_GOLDEN=1 build/tests/twistbench_sim_tests --gtest_filter='GoldenTest.*'
// and say in the commit why they changed.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sim/loader/scenario_loader.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = TWISTBENCH_SOURCE_DIR;
const fs::path kGolden = kSource / "tests" / "data" / "golden_hashes.txt";

// FNV-1a, 64 bits: stable across runs and builds, unlike std::hash
std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

// every bundled scenario, by path relative to the source folder, with the overrides of its case
std::vector<std::pair<std::string, std::vector<std::string>>> Cases() {
  std::vector<std::pair<std::string, std::vector<std::string>>> cases;
  std::vector<fs::path> files;
  for (const fs::path& dir : {kSource / "scenarios", kSource / "scenarios" / "disturbances"}) {
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".yaml") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) cases.push_back({fs::relative(f, kSource).string(), {}});
  for (const char* law : {"smc", "smc_bl", "fl"}) {
    cases.push_back({"scenarios/paper_path.yaml", {std::string("controller.type=") + law}});
  }
  return cases;
}

TEST(GoldenTest, BundledScenariosGiveTheRecordedLogsAndMetrics) {
  std::map<std::string, std::string> expected;
  {
    std::ifstream in(kGolden);
    std::string name, hash;
    while (in >> name >> hash) expected[name] = hash;
  }
  std::map<std::string, std::string> measured;
  for (const auto& [file, overrides] : Cases()) {
    LoadResult loaded = LoadScenario(kSource / file, overrides);
    for (const ConfigError& e : loaded.errors) ADD_FAILURE() << e.Format();
    if (!loaded.scenario) continue;
    const RunResult r = RunScenario(*loaded.scenario);
    std::string key = file;
    for (const std::string& o : overrides) key += "[" + o + "]";
    measured[key + ":log"] = fmt::format("{:016x}", Fnv1a(FormatLogCsv(r)));
    measured[key + ":metrics"] =
        fmt::format("{:016x}", Fnv1a(FormatMetricsJson(*loaded.scenario, r)));
  }
  if (std::getenv("TWISTBENCH_UPDATE_GOLDEN") != nullptr) {
    std::ofstream out(kGolden);
    for (const auto& [k, v] : measured) out << k << " " << v << "\n";
    GTEST_SKIP() << "wrote " << kGolden;
  }
  EXPECT_EQ(measured.size(), expected.size()) << "cases added or removed: regenerate";
  for (const auto& [k, v] : measured) {
    const auto it = expected.find(k);
    if (it == expected.end()) {
      ADD_FAILURE() << k << ": no recorded hash";
    } else {
      EXPECT_EQ(v, it->second) << k << " changed";
    }
  }
}

}  // namespace
}  // namespace twistbench
