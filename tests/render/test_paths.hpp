#pragma once
// paths the render tests share: the source tree's files and a fresh scratch folder per test

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace twistbench::render::testing {

inline std::string SourcePath(const std::string& relative) {
  return std::string(TWISTBENCH_SOURCE_DIR) + "/" + relative;
}

inline std::string PioneerMesh() { return SourcePath("models/pioneer3dx.obj"); }

/// An empty folder named after the running test, under the system's temporary folder.
inline std::filesystem::path ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("twistbench_render_test_" + std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace twistbench::render::testing
