#include "sim/loader/disturbance_loader.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "sim/config/schema_archive.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/disturbances/reading.hpp"
#include "sim/loader/scenario_loader.hpp"

namespace twistbench::yaml_read {
namespace {

using Kind = TreeNode::Kind;

// every key of every type, for the unknown-key check and its suggestions: those of the entry's
// own type (`own`, when its `type` names one) first, so that a misspelling nearest to a key of
// its own type and to one of another's is told its own
std::vector<std::string_view> AllKeys(const DisturbanceKind* own = nullptr) {
  std::vector<std::string_view> keys = {"type", "stream"};
  const auto add = [&](const DisturbanceKind& kind) {
    for (const std::string_view key : DisturbanceKeys(kind)) {
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    }
  };
  if (own != nullptr) add(*own);
  for (const DisturbanceKind* kind : DisturbanceKinds()) add(*kind);
  return keys;
}

// the kind an entry's `type` names, if it names one
const DisturbanceKind* NamedKind(const TreeNode& entry) {
  const TreeNode* type = entry.kind == TreeNode::Kind::kMap ? entry.Find("type") : nullptr;
  if (type == nullptr || type->kind != TreeNode::Kind::kScalar) return nullptr;
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    if (type->text == kind->name) return kind;
  }
  return nullptr;
}

// `wheel`: right, left or both
void ReadWheel(const MapReader& map, DisturbanceSpec& spec) {
  const TreeNode* node = map.Get("wheel");
  if (node == nullptr) return;
  if (const auto wheel =
          AsOneOf<WheelSelect>(map.errors(), *node, map.Path("wheel"), YamlNames(WheelSelect{}))) {
    spec.wheel = *wheel;
  }
}

// one entry of the list; its stream is the hash of its text (`seen` counts identical texts)
void ReadEntry(const TreeNode& node, std::size_t index, const DisturbanceContext& context,
               ErrorList& errors, std::map<std::uint64_t, int>& seen,
               std::vector<DisturbanceSpec>& out) {
  const MapReader map(errors, node, IndexPath("disturbances", index), AllKeys(NamedKind(node)));
  if (!map.ok()) return;
  DisturbanceSpec spec;
  spec.index = static_cast<int>(index);

  // the random stream: the entry's own text, an identical copy told apart by its rank
  const std::string text = EmitYaml(node);
  const std::uint64_t base = Fnv1a64(text);
  const int copies = seen[base]++;
  spec.stream = copies == 0 ? base : Fnv1a64(fmt::format("{}#{}", text, copies));
  if (const TreeNode* stream = map.Get("stream")) {
    if (const auto value = AsSeed(errors, *stream, map.Path("stream"))) spec.stream = *value;
  }

  // the type: without a valid one nothing more is known about the keys
  const TreeNode* type_node = map.Require("type");
  if (type_node == nullptr) return;
  std::vector<std::pair<std::string_view, const DisturbanceKind*>> names;
  for (const DisturbanceKind* kind : DisturbanceKinds()) names.emplace_back(kind->name, kind);
  const auto found = AsOneOf<const DisturbanceKind*>(errors, *type_node, map.Path("type"), names);
  if (!found) return;
  const DisturbanceKind& kind = **found;
  spec.type = kind.type;

  // physics on the kinematic backend
  if (kind.physics_only && context.backend && !IsPhysicsEngine(*context.backend)) {
    errors.Add(
        type_node->source, map.Path("type"),
        fmt::format("needs robot.backend: {} (got {})", BackendsTaking(schema::Backends::Engines()),
                    BackendName(*context.backend)));
  }

  // keys of another type; static terrain has no window
  const bool terrain = kind.window == WindowKeys::kTerrain;
  const std::vector<std::string_view> own = DisturbanceKeys(kind);
  for (const std::string_view key : AllKeys()) {
    if (key == "type" || key == "stream" || map.Get(key) == nullptr) continue;
    if (std::find(own.begin(), own.end(), key) != own.end()) continue;
    if (terrain && (key == "start_s" || key == "duration_s")) {
      AtKey(map, key,
            fmt::format("terrain geometry is there for the whole run (got {})",
                        Describe(*map.Get(key))));
    } else {
      AtKey(map, key, fmt::format("not used by type {}", kind.name));
    }
  }

  // the window and `wheel`, unless the type reads them itself; then its own keys
  if (kind.window != WindowKeys::kByProfile) {
    if (!terrain) ReadWindow(map, context, true, spec);
    ReadWheel(map, spec);
  }
  if (kind.read != nullptr) kind.read(map, context, spec);
  out.push_back(std::move(spec));
}

}  // namespace

std::uint64_t Fnv1a64(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const char c : text) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  return hash;
}

void ReadDisturbances(const TreeNode& node, const DisturbanceContext& context, ErrorList& errors,
                      std::vector<DisturbanceSpec>& out) {
  if (node.kind != Kind::kList) {
    errors.Add(node.source, "disturbances",
               fmt::format("expected a list of disturbances (got {})", Describe(node)));
    return;
  }
  std::map<std::uint64_t, int> seen;
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    ReadEntry(node.children[i], i, context, errors, seen, out);
  }
}

void ReadParameterErrors(const TreeNode& node, const DisturbanceContext& context, ErrorList& errors,
                         ParameterErrors& out) {
  const MapReader map(errors, node, "parameter_errors",
                      {"wheel_radius", "track", "mass", "inertia", "d"});
  if (!map.ok()) return;
  // the mass error is the whole robot's; the wheels and the caster keep theirs, so the chassis
  // takes the change and must keep a positive mass
  const RobotModel& model = context.model;
  const double parts_kg = model.mass_kg - ChassisMassKg(model);
  struct Parameter {
    std::string_view key;
    std::optional<ParameterError>& field;
    std::string_view absolute_key;  // empty: relative only
    bool physics_only;
    double believed;
    double floor;  // the plant value must stay above it
  };
  const Parameter parameters[] = {
      {"wheel_radius", out.wheel_radius, "absolute_m", false, model.geometry.wheel_radius_m, 0.0},
      {"track", out.track, "absolute_m", false, model.geometry.track_m, 0.0},
      {"mass", out.mass, "absolute_kg", true, model.mass_kg, parts_kg},
      {"inertia", out.inertia, "", true, 1.0, 0.0},
      {"d", out.d, "absolute_m", false, context.d_m, 0.0},
  };
  for (const Parameter& parameter : parameters) {
    const TreeNode* value = map.Get(parameter.key);
    if (value == nullptr) continue;
    const std::string path = map.Path(parameter.key);
    if (parameter.physics_only && context.backend && !IsPhysicsEngine(*context.backend)) {
      AtKey(
          map, parameter.key,
          fmt::format("needs robot.backend: {} (got {})",
                      BackendsTaking(schema::Backends::Engines()), BackendName(*context.backend)));
    }
    std::vector<std::string_view> keys = {"relative"};
    if (!parameter.absolute_key.empty()) keys.push_back(parameter.absolute_key);
    const MapReader entry(errors, *value, path, keys);
    if (!entry.ok()) continue;

    // exactly one of relative and absolute
    const TreeNode* relative = entry.Get("relative");
    const TreeNode* absolute =
        parameter.absolute_key.empty() ? nullptr : entry.Get(parameter.absolute_key);
    if (parameter.absolute_key.empty()) {
      if (entry.Require("relative") == nullptr) continue;
    } else if ((relative == nullptr) == (absolute == nullptr)) {
      errors.Add(value->source, path,
                 fmt::format("expected exactly one of relative, {} (got {})",
                             parameter.absolute_key, relative == nullptr ? "neither" : "both"));
      continue;
    }

    // the plant value must stay positive
    const bool is_relative = relative != nullptr;
    const TreeNode& number = is_relative ? *relative : *absolute;
    const std::string number_path = entry.Path(is_relative ? "relative" : parameter.absolute_key);
    const auto parsed = AsNumber(errors, number, number_path);
    if (!parsed) continue;
    const double limit = is_relative ? parameter.floor / parameter.believed - 1.0
                                     : parameter.floor - parameter.believed;
    if (!(*parsed > limit)) {
      errors.Add(number.source, number_path,
                 fmt::format("must be > {:.6g} so that the {} stays positive (got {})", limit,
                             parameter.floor > 0.0 ? "chassis's mass (the robot's less its "
                                                     "wheels and caster)"
                                                   : "plant value",
                             Describe(number)));
      continue;
    }
    parameter.field = ParameterError{is_relative, *parsed};
  }
}

}  // namespace twistbench::yaml_read

namespace twistbench {
namespace {

// `wheel`, as a key of its own (what the types that have it share)
struct WheelKey {
  WheelSelect wheel = WheelSelect::kBoth;
  template <typename Archive>
  void Serialize(Archive& a) {
    a.Visit(schema::F(wheel, {.key = "wheel", .doc = "the wheels it acts on"}));
  }
};

}  // namespace

std::string DisturbanceKeysMarkdown() {
  std::string out;
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    std::string marks;
    if (kind->physics_only)
      marks = kind->window == WindowKeys::kTerrain ? "engine, static" : "engine";
    out += fmt::format("### `{}`{}\n\n{}", kind->name,
                       marks.empty() ? "" : fmt::format(" ({})", marks), kind->doc);
    if (*kind->rules != '\0') out += fmt::format(" {}", kind->rules);
    out += kind->window == WindowKeys::kTerrain
               ? " No window: it is built before the run and stays for all of it.\n\n"
               : " Its window: `start_s`, `duration_s`.\n\n";
    yaml_read::MarkdownArchive archive(true, kind->name);
    if (kind->wheel) WheelKey{}.Serialize(archive);
    if (kind->key_rows != nullptr) archive.rows += kind->key_rows(kind->name);
    out += archive.rows.empty()
               ? std::string("No keys of its own.\n\n")
               : "| key | type, unit | default | rule |\n|---|---|---|---|\n" + archive.rows + "\n";
  }
  return out;
}

}  // namespace twistbench
