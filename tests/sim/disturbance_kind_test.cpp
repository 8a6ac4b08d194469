// The registry of disturbance types (sim/disturbances/disturbance_kind.hpp) against itself and
// against docs/disturbances.md: every type registered once, documented with its keys, and
// acting on its own path.

#include "sim/disturbances/disturbance_kind.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace twistbench {
namespace {

// the sections under "## Types" of docs/disturbances.md (each `### \`name\`` up to the next
// heading), by type name
std::map<std::string, std::string> DocumentedTypes() {
  std::ifstream in(std::string(TWISTBENCH_SOURCE_DIR) + "/docs/disturbances.md");
  std::map<std::string, std::string> sections;
  std::string line, name;
  bool in_types = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) in_types = line == "## Types";
    if (line.rfind("#", 0) == 0) name.clear();
    if (!in_types) continue;
    if (line.rfind("### `", 0) == 0) {
      name = line.substr(5, line.find('`', 5) - 5);
      sections[name] = line + "\n";
    } else if (!name.empty()) {
      sections[name] += line + "\n";
    }
  }
  return sections;
}

// the whole of docs/disturbances.md
std::string DisturbancesDoc() {
  std::ifstream in(std::string(TWISTBENCH_SOURCE_DIR) + "/docs/disturbances.md");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(DisturbanceKindTest, RegistryHasEveryTypeOnceAndFindsItByType) {
  std::set<std::string> names;
  std::set<DisturbanceType> types;
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    EXPECT_TRUE(names.insert(kind->name).second) << kind->name;
    EXPECT_TRUE(types.insert(kind->type).second) << kind->name;
    EXPECT_EQ(&KindOf(kind->type), kind) << kind->name;
    EXPECT_STREQ(DisturbanceTypeName(kind->type), kind->name);
  }
}

TEST(DisturbanceKindTest, RegistryListsExactlyTheDocumentedTypes) {
  const std::map<std::string, std::string> documented = DocumentedTypes();
  std::set<std::string> registered;
  for (const DisturbanceKind* kind : DisturbanceKinds()) registered.insert(kind->name);
  std::set<std::string> in_docs;
  for (const auto& [name, row] : documented) in_docs.insert(name);
  EXPECT_EQ(registered, in_docs);
}

// each type's section (generated from its kind and its struct's `Serialize`) has a row for each
// of its keys but the window's, none for a key of another type (`only`: a torque has no
// `point_m`), and says whether it needs an engine and whether it is static terrain
TEST(DisturbanceKindTest, EachDocumentedSectionNamesTheTypesKeysAndBackend) {
  const std::map<std::string, std::string> documented = DocumentedTypes();
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    const auto section = documented.find(kind->name);
    if (section == documented.end())
      continue;  // reported by RegistryListsExactlyTheDocumentedTypes
    const std::vector<std::string_view> keys = DisturbanceKeys(*kind);
    for (const std::string_view key : keys) {
      if (key == "start_s" || key == "duration_s") continue;
      EXPECT_NE(section->second.find(fmt::format("| `{}` |", key)), std::string::npos)
          << kind->name << ": " << key;
    }
    if (kind->schema != nullptr) {
      for (const schema::Meta& meta : kind->schema()) {
        if (std::find(keys.begin(), keys.end(), meta.key) != keys.end()) continue;
        EXPECT_EQ(section->second.find(fmt::format("| `{}` |", meta.key)), std::string::npos)
            << kind->name << " documents " << meta.key << ", a key of type " << meta.only;
      }
    }
    const std::string head = section->second.substr(0, section->second.find('\n'));
    EXPECT_EQ(head.find("(engine") != std::string::npos, kind->physics_only) << kind->name;
    EXPECT_EQ(head.find("static") != std::string::npos, kind->window == WindowKeys::kTerrain)
        << kind->name;
  }
}

// a type's keys are its window's, `wheel` and its struct's, each once
TEST(DisturbanceKindTest, ATypesKeysAreItsWindowItsWheelAndItsDeclarations) {
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    const std::vector<std::string_view> keys = DisturbanceKeys(*kind);
    const std::set<std::string_view> unique(keys.begin(), keys.end());
    EXPECT_EQ(unique.size(), keys.size()) << kind->name;
    EXPECT_EQ(unique.count("start_s") == 1, kind->window != WindowKeys::kTerrain) << kind->name;
    EXPECT_EQ(unique.count("wheel") == 1, kind->wheel) << kind->name;
    EXPECT_EQ(keys.size(), (kind->window != WindowKeys::kTerrain ? 2u : 0u) +
                               (kind->wheel ? 1u : 0u) + OwnKeys(*kind).size())
        << kind->name;
  }
  // a force and a torque share their struct, not their keys
  const std::vector<std::string_view> force = DisturbanceKeys(KindOf(DisturbanceType::kForce));
  const std::vector<std::string_view> torque = DisturbanceKeys(KindOf(DisturbanceType::kTorque));
  EXPECT_NE(std::find(force.begin(), force.end(), "point_m"), force.end());
  EXPECT_EQ(std::find(torque.begin(), torque.end(), "point_m"), torque.end());
  EXPECT_EQ(std::find(torque.begin(), torque.end(), "force_n"), torque.end());
  EXPECT_NE(std::find(torque.begin(), torque.end(), "impulse_nms"), torque.end());
}

TEST(DisturbanceKindTest, DocumentedUnknownTypeMessageListsTheRegistryInOrder) {
  std::string names;
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    names += names.empty() ? "" : ", ";
    names += kind->name;
  }
  EXPECT_NE(DisturbancesDoc().find(
                fmt::format("`disturbances[0].type: must be one of {} (got wind)`", names)),
            std::string::npos);
}

// Each type is the file of its name (sim/disturbances/NAME.cpp), from which its enum
// value and its place in the registry are generated: in file-name order, the value its own.
TEST(DisturbanceKindTest, EachTypeIsTheFileOfItsName) {
  const std::filesystem::path folder =
      std::filesystem::path(TWISTBENCH_SOURCE_DIR) / "sim" / "disturbances";
  std::string previous;
  int position = 0;
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    EXPECT_TRUE(std::filesystem::is_regular_file(folder / (std::string(kind->name) + ".cpp")))
        << kind->name;
    EXPECT_LT(previous, kind->name);
    previous = kind->name;
    EXPECT_EQ(static_cast<int>(kind->type), position) << kind->name << " has another type's value";
    EXPECT_EQ(&KindOf(kind->type), kind) << kind->name;
    ++position;
  }
  // every file of the folder but the helpers is a type
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() == ".cpp" && stem != "reading" && stem != "registry" &&
        stem != "wrench") {
      ++files;
    }
  }
  EXPECT_EQ(position, files);
}

// a physics type (engines only) acts through physics hooks only, any other type through the
// command or sensor path only
TEST(DisturbanceKindTest, EveryTypeActsOnItsOwnPath) {
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    const bool command_or_sensor = kind->command != nullptr || kind->twist != nullptr ||
                                   kind->count_factor != nullptr || kind->reading != nullptr;
    const bool physics = kind->physics != nullptr || kind->build != nullptr;
    EXPECT_EQ(physics, kind->physics_only) << kind->name;
    EXPECT_NE(command_or_sensor, kind->physics_only) << kind->name;
  }
}

// a type with values of its own reads them and lists them (its loading test compares the
// listing); one without (motor_failure) has neither, and a payload is physics
TEST(DisturbanceKindTest, ATypeThatReadsValuesListsThem) {
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    EXPECT_EQ(kind->read != nullptr, kind->values != nullptr) << kind->name;
    EXPECT_EQ(kind->schema != nullptr, kind->values != nullptr) << kind->name;
    EXPECT_EQ(kind->key_rows != nullptr, kind->values != nullptr) << kind->name;
    EXPECT_NE(*kind->doc, '\0') << kind->name;
    EXPECT_TRUE(kind->payload == nullptr || kind->physics_only) << kind->name;
  }
}

}  // namespace
}  // namespace twistbench
