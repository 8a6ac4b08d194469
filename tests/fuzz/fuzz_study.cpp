// Fuzz target: the study loader (bases, sweeps, Monte-Carlo distributions, controllers,
// overrides) and the run enumeration. A study names its bases relative to its own folder, so
// the input is written as a study inside a scratch copy of the bundled tree (scenarios/ and
// models/ linked file by file), where the bundled studies' "../paper_path.yaml" resolves.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/study/study.hpp"

namespace fs = std::filesystem;

namespace {

// <tmp>/twistbench-fuzz-<pid>/scenarios/studies/input.yaml, beside links to the bundled files
fs::path StudyPath() {
  static const fs::path path = [] {
    const fs::path root =
        fs::temp_directory_path() / ("twistbench-fuzz-" + std::to_string(getpid()));
    const fs::path source = TWISTBENCH_SOURCE_DIR;
    for (const char* folder : {"scenarios", "models"}) {
      for (const auto& entry : fs::recursive_directory_iterator(source / folder)) {
        const fs::path target = root / fs::relative(entry.path(), source);
        if (entry.is_directory()) {
          fs::create_directories(target);
        } else {
          fs::create_directories(target.parent_path());
          fs::create_symlink(entry.path(), target);
        }
      }
    }
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("twistbench-fuzz-" + std::to_string(getpid())),
                     ec);
    });
    return root / "scenarios" / "studies" / "input.yaml";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path path = StudyPath();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const twistbench::StudyLoadResult loaded = twistbench::LoadStudy(path);
  if (!loaded.study) {
    for (const twistbench::ConfigError& e : loaded.errors) (void)e.Format();
    return 0;
  }
  (void)twistbench::ParameterNames(*loaded.study);
  (void)twistbench::EnumerateRuns(*loaded.study);
  return 0;
}
