// The registry of disturbance types (sim/scenario/disturbance_kind.hpp) against itself and
// against docs/disturbances.md: every type registered once, documented with its keys, and
// acting on its own path.

#include "sim/scenario/disturbance_kind.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace twistbench {
namespace {

// the rows of the table under "## Types" (up to the next heading) of docs/disturbances.md, by
// type name
std::map<std::string, std::string> DocumentedTypes() {
  std::ifstream in(std::string(TWISTBENCH_SOURCE_DIR) + "/docs/disturbances.md");
  std::map<std::string, std::string> rows;
  std::string line;
  bool in_types = false;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) in_types = line == "## Types";
    if (!in_types || line.rfind("| `", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    rows[line.substr(3, end - 3)] = line;
  }
  return rows;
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

TEST(DisturbanceKindTest, EachDocumentedRowNamesTheTypesKeysAndBackend) {
  const std::map<std::string, std::string> documented = DocumentedTypes();
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    const auto row = documented.find(kind->name);
    if (row == documented.end()) continue;  // reported by RegistryListsExactlyTheDocumentedTypes
    // the window keys are documented once, under "The window"
    for (const std::string_view key : kind->keys) {
      if (key == "start_s" || key == "duration_s") continue;
      EXPECT_NE(row->second.find(fmt::format("`{}`", key)), std::string::npos)
          << kind->name << ": " << key;
    }
    const std::string head = row->second.substr(0, row->second.find('|', 1));
    EXPECT_EQ(head.find("(engine") != std::string::npos, kind->physics_only) << kind->name;
    EXPECT_EQ(head.find("static") != std::string::npos, kind->window == WindowKeys::kTerrain)
        << kind->name;
  }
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

// Each type is the file of its name (sim/scenario/disturbances/NAME.cpp), from which its enum
// value and its place in the registry are generated: in file-name order, the value its own.
TEST(DisturbanceKindTest, EachTypeIsTheFileOfItsName) {
  const std::filesystem::path folder =
      std::filesystem::path(TWISTBENCH_SOURCE_DIR) / "sim" / "scenario" / "disturbances";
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
    if (entry.path().extension() == ".cpp" && stem != "reading" && stem != "wrench") ++files;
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
    EXPECT_TRUE(kind->payload == nullptr || kind->physics_only) << kind->name;
  }
}

}  // namespace
}  // namespace twistbench
