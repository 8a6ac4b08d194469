// The loader's guard, as GoldenTest is the runs': every message the scenario loader gives, for
// every scenario file in scenarios/ and tests/data/, for bad values of every key that
// docs/scenario.md documents (given with --set), and for each key of two full scenario files
// given a bad value in the file, against tests/data/loader_messages.txt. A change of how keys are
// declared or read (the struct as the schema) must leave every line as it is:
// the same problems, in the same order, at the same file:line:col, with the same words. After
// a deliberate change of a message, regenerate with
//   TWISTBENCH_UPDATE_GOLDEN=1 build/tests/twistbench_sim_tests
//   --gtest_filter='LoaderMessagesTest.*'
// and say in the commit why it changed. Paths are written relative to the source folder.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "sim/laws/plugin_law.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/recorder.hpp"
#include "sim/run/runner.hpp"

namespace twistbench {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = TWISTBENCH_SOURCE_DIR;
const fs::path kPinned = kSource / "tests" / "data" / "loader_messages.txt";

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// the message with the source folder written as <src> and the plugin search path as <laws>, so
// that the file is the same in any checkout and build folder
std::string Portable(std::string text) {
  for (const std::filesystem::path& folder : LawPluginSearchPath()) {
    const std::string laws = folder.string();
    for (std::size_t at = text.find(laws); at != std::string::npos; at = text.find(laws, at)) {
      text.replace(at, laws.size(), "<laws>");
    }
  }
  const std::string src = kSource.string();
  for (std::size_t at = text.find(src); at != std::string::npos; at = text.find(src, at)) {
    text.replace(at, src.size(), "<src>");
  }
  return text;
}

// every scenario file (a duration_s at the top level: studies, suites and tunes have none), by
// path relative to the source folder, in order
std::vector<std::string> ScenarioFiles() {
  std::vector<std::string> files;
  for (const char* dir : {"scenarios", "tests/data"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kSource / dir)) {
      if (!entry.is_regular_file() || entry.path().extension() != ".yaml") continue;
      std::string text = "\n";
      text += ReadText(entry.path());
      if (text.find("\nduration_s:") == std::string::npos) continue;
      files.push_back(fs::relative(entry.path(), kSource).generic_string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// every key of docs/scenario.md's key table (the rows BackendKeysTest walks too)
std::vector<std::string> DocumentedKeys() {
  std::ifstream doc(kSource / "docs" / "scenario.md");
  const std::regex row(R"(^\| `([a-z_A-Z.]+)` \|)");
  std::vector<std::string> keys;
  std::string line;
  bool in_keys = false;
  while (std::getline(doc, line)) {
    if (line.rfind("## ", 0) == 0 || line.rfind("### ", 0) == 0) in_keys = line == "## Keys";
    std::smatch m;
    if (in_keys && std::regex_search(line, m, row)) keys.push_back(m[1].str());
  }
  return keys;
}

void Record(const LoadResult& r, std::vector<std::string>& lines) {
  if (r.errors.empty()) lines.push_back("  ok");
  for (const ConfigError& e : r.errors) lines.push_back("  " + Portable(e.Format()));
}

TEST(LoaderMessagesTest, EveryMessageIsThePinnedOne) {
  std::vector<std::string> lines;
  const std::vector<std::string> files = ScenarioFiles();
  ASSERT_GT(files.size(), 20u);
  for (const std::string& file : files) {
    lines.push_back(file);
    Record(LoadScenario(kSource / file), lines);
  }
  // each documented key given a word, a negative number, a map and a list, and misspelt, on
  // the paper's scenario on the Bullet robot
  const std::vector<std::string> keys = DocumentedKeys();
  ASSERT_GT(keys.size(), 30u);
  const fs::path base = kSource / "scenarios" / "paper_path_bullet.yaml";
  for (const std::string& key : keys) {
    for (const std::string value : {"x", "-1", "{}", "[1, 2, 3]"}) {
      const std::string set = key + "=" + value;
      lines.push_back("--set " + set);
      Record(LoadScenario(base, {set}), lines);
    }
    const std::string misspelt = key + "x=1";
    lines.push_back("--set " + misspelt);
    Record(LoadScenario(base, {misspelt}), lines);
  }

  // each `key: value` line of two full scenarios given the value x in the file: the messages
  // at the file's own line and column, nested keys included
  const std::regex key_value(R"(^(\s*-?\s*[A-Za-z_][A-Za-z0-9_]*: )(\S.*)$)");
  for (const char* name : {"tests/data/scenario_full.yaml", "scenarios/disturbances/push.yaml"}) {
    const fs::path file = kSource / name;
    std::vector<std::string> text;
    {
      std::ifstream in(file);
      for (std::string line; std::getline(in, line);) text.push_back(line);
    }
    for (std::size_t i = 0; i < text.size(); ++i) {
      std::smatch m;
      if (!std::regex_match(text[i], m, key_value)) continue;
      std::string yaml;
      for (std::size_t j = 0; j < text.size(); ++j) {
        yaml += (j == i ? m[1].str() + "x" : text[j]) + "\n";
      }
      lines.push_back(std::string(name) + ":" + std::to_string(i + 1) + " given x");
      Record(LoadScenarioFromString(yaml, file), lines);
    }
  }

  std::string measured;
  for (const std::string& line : lines) measured += line + "\n";
  if (std::getenv("TWISTBENCH_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(kPinned) << measured;
    GTEST_SKIP() << "wrote " << kPinned;
  }
  const std::string pinned = ReadText(kPinned);
  if (measured == pinned) return;
  // the first line that differs, with what came before it
  std::istringstream a(measured), b(pinned);
  std::string la, lb, context;
  for (int n = 1;; ++n) {
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (!more_a && !more_b) break;
    if (!more_a || !more_b || la != lb) {
      ADD_FAILURE() << "line " << n << " of " << kPinned.filename().string() << " (after \""
                    << context << "\")\n  pinned:   " << (more_b ? lb : "<end>")
                    << "\n  measured: " << (more_a ? la : "<end>");
      break;
    }
    if (la.rfind("  ", 0) != 0) context = la;
  }
}

// The record a run writes (scenario.yaml, LoadResult::effective_yaml) states every number the
// run used, defaults included, so that it replays the same when a default changes: loaded again
// it is accepted, it is its own record (nothing more to add, nothing lost) and it runs the same.
TEST(EffectiveScenarioTest, EveryBundledScenarioIsItsOwnRecord) {
  const std::vector<std::string> files = ScenarioFiles();
  ASSERT_GT(files.size(), 20u);
  int valid = 0;
  for (const std::string& name : files) {
    const fs::path file = kSource / name;
    const LoadResult first = LoadScenario(file);
    if (!first.errors.empty()) continue;  // tests/data holds invalid ones on purpose
    ++valid;
    const LoadResult again = LoadScenarioFromString(first.effective_yaml, file);
    for (const ConfigError& e : again.errors) ADD_FAILURE() << name << ": " << e.Format();
    EXPECT_EQ(again.effective_yaml, first.effective_yaml) << name;
  }
  EXPECT_GT(valid, 15);
}

TEST(EffectiveScenarioTest, StatesTheDefaultsTheBackendTakes) {
  const LoadResult bullet = LoadScenario(kSource / "scenarios" / "paper_path_bullet.yaml");
  ASSERT_TRUE(bullet.errors.empty());
  const std::string& b = bullet.effective_yaml;
  // the file names neither: they are the defaults
  ASSERT_EQ(ReadText(kSource / "scenarios" / "paper_path_bullet.yaml").find("physics_rate_hz"),
            std::string::npos);
  EXPECT_NE(b.find(fmt::format("\nphysics_rate_hz: {}\n",
                               TraitsOf(BackendType::kBullet).default_rate_hz)),
            std::string::npos)
      << b;
  EXPECT_NE(b.find("\n  bullet:\n    solver_iterations: 10\n"), std::string::npos) << b;
  EXPECT_NE(b.find("\n  sensors:\n    gyro_rate_hz: 100\n"), std::string::npos) << b;
  EXPECT_NE(b.find("\n  phi_d_deg: -135\n"), std::string::npos) << b;
  // no limit is no key (.inf is not a number a file may hold)
  EXPECT_EQ(b.find("dv_max_mps2"), std::string::npos) << b;
  // numbers the loader reads with its own code are stated too
  EXPECT_NE(b.find("\n    gyro_weight: 1\n"), std::string::npos) << b;
  EXPECT_NE(b.find("\nseed: "), std::string::npos) << b;

  const LoadResult kinematic = LoadScenario(kSource / "scenarios" / "paper_path.yaml");
  ASSERT_TRUE(kinematic.errors.empty());
  // the keys the kinematic robot refuses are not written for it
  EXPECT_EQ(kinematic.effective_yaml.find("sensors:"), std::string::npos);
  EXPECT_EQ(kinematic.effective_yaml.find("bullet:"), std::string::npos);

  const std::string arcos_yaml =
      "name: a\nduration_s: 2\nrobot: {backend: arcos, model: ../models/pioneer3dx.yaml, "
      "arcos: {port: 8101}}\nreference: {type: velocity_profile, knots: [[0, 0.1, 0]]}\n"
      "controller: {type: stsmc}\n";
  const LoadResult arcos =
      LoadScenarioFromString(arcos_yaml, kSource / "scenarios" / "arcos_record.yaml");
  ASSERT_TRUE(arcos.errors.empty()) << arcos.errors.front().Format();
  const std::string& a = arcos.effective_yaml;
  EXPECT_EQ(a.find("physics_rate_hz"), std::string::npos) << a;
  // the planner's keys belong to waypoints references only; the arcos map is as written
  EXPECT_EQ(a.find("v_max_mps"), std::string::npos) << a;
  EXPECT_EQ(a.find("timeout_s"), std::string::npos) << a;
  EXPECT_NE(a.find("\n  period_s: 0.1\n"), std::string::npos) << a;
  const LoadResult arcos_again =
      LoadScenarioFromString(a, kSource / "scenarios" / "arcos_record.yaml");
  EXPECT_TRUE(arcos_again.errors.empty()) << a;
  // a velocity profile starts its virtual robot at a stated pose
  EXPECT_NE(a.find("\n  initial_pose:\n    x_m: 0\n    y_m: 0\n    theta_deg: 0\n"),
            std::string::npos)
      << a;

  // a default that means "not given" is not stated: snapshots at times_s get no every_s: 0
  const fs::path paper = kSource / "scenarios" / "paper_path.yaml";
  const LoadResult times =
      LoadScenarioFromString(ReadText(paper) + "snapshots: {times_s: [1]}\n", paper);
  ASSERT_TRUE(times.errors.empty()) << times.errors.front().Format();
  EXPECT_EQ(times.effective_yaml.find("every_s"), std::string::npos) << times.effective_yaml;
  const LoadResult times_again = LoadScenarioFromString(times.effective_yaml, paper);
  for (const ConfigError& e : times_again.errors) ADD_FAILURE() << e.Format();
}

TEST(EffectiveScenarioTest, TheRecordRunsTheSame) {
  for (const auto& [name, overrides] :
       std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"paper_path.yaml", {}}, {"paper_path_bullet.yaml", {"duration_s=12"}}}) {
    const fs::path file = kSource / "scenarios" / name;
    const LoadResult first = LoadScenario(file, overrides);
    ASSERT_TRUE(first.errors.empty()) << name;
    const LoadResult record = LoadScenarioFromString(first.effective_yaml, file);
    ASSERT_TRUE(record.errors.empty()) << name;
    EXPECT_EQ(FormatLogCsv(RunScenario(*record.scenario)),
              FormatLogCsv(RunScenario(*first.scenario)))
        << name;
  }
}

}  // namespace
}  // namespace twistbench
