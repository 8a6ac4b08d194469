#include "sim/loader/scenario_loader.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <initializer_list>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "sim/config/schema_archive.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/laws/plugin_law.hpp"
#include "sim/loader/disturbance_loader.hpp"
#include "sim/loader/reference_csv.hpp"
#include "sim/loader/yaml_tree.hpp"

namespace twistbench {

namespace {

// bounds on the work one run may ask for (docs/limits.md)
constexpr double kMaxPhysicsSteps = 2e8;  // about 30 min of the Bullet robot on this machine
constexpr int kMaxSnapshots = 10000;

}  // namespace

namespace {

using yaml_read::AsEnum;
using yaml_read::AsNumber;
using yaml_read::AsNumberList;
using yaml_read::AsOneOf;
using yaml_read::AsSeed;
using yaml_read::AsString;
using yaml_read::AsWholeNumber;
using yaml_read::BackendRefusals;
using yaml_read::Bound;
using yaml_read::Describe;
using yaml_read::ErrorList;
using yaml_read::IndexPath;
using yaml_read::Items;
using yaml_read::JoinPath;
using yaml_read::KnownKeys;
using yaml_read::MapReader;
using yaml_read::ReadNumber;
using yaml_read::ReadNumbersOf;
using yaml_read::Source;
using yaml_read::TreeNode;
using Kind = TreeNode::Kind;

// a file named relative to the scenario's folder: the name for messages (relative as the user
// gave the scenario) and the absolute path
struct ResolvedPath {
  std::string display;
  std::filesystem::path absolute;
};

ResolvedPath Resolve(const std::filesystem::path& scenario_file, const std::string& text) {
  const std::filesystem::path written(text);
  const std::filesystem::path joined =
      written.is_absolute() ? written : scenario_file.parent_path() / written;
  return ResolvedPath{joined.lexically_normal().string(),
                      std::filesystem::absolute(joined).lexically_normal()};
}

// a required, non-empty path string, resolved
std::optional<ResolvedPath> ReadPath(const MapReader& map, std::string_view key, bool required,
                                     const std::filesystem::path& scenario_file) {
  const TreeNode* node = required ? map.Require(key) : map.Get(key);
  if (node == nullptr) return std::nullopt;
  const auto text = AsString(map.errors(), *node, map.Path(key));
  if (!text) return std::nullopt;
  if (text->empty()) {
    map.errors().Add(node->source, map.Path(key), "must not be empty (got \"\")");
    return std::nullopt;
  }
  return Resolve(scenario_file, *text);
}

// the robot's model file (RobotModel::Serialize): every key required
void ReadModel(const TreeNode& root, ErrorList& errors, RobotModel& model) {
  const MapReader map(errors, root, "", KnownKeys<RobotModel>());
  if (!map.ok()) return;
  if (const TreeNode* node = map.Require("name")) {
    if (const auto name = AsString(errors, *node, "name")) model.name = *name;
  }
  ReadNumbersOf(map, model);
  // the engines' chassis is the robot less its wheels and caster: it must weigh something
  if (const TreeNode* mass = map.Get("mass_kg");
      mass != nullptr && model.mass_kg > 0.0 && !(ChassisMassKg(model) > 0.0)) {
    errors.Add(mass->source, "mass_kg",
               fmt::format("must be more than the two wheels and the caster, 2 wheel_mass_kg + "
                           "caster_mass_kg = {:g} kg (got {})",
                           2.0 * model.wheel_mass_kg + model.caster_mass_kg, Describe(*mass)));
  }
  // the velocity model's masses and time constants are positive
  const TreeNode* theta = map.Get("dynamic_theta");
  for (const std::size_t i : {0U, 1U, 3U, 5U}) {
    if (theta != nullptr && theta->kind == Kind::kList && theta->children.size() == 6 &&
        !(model.dynamic_theta[i] > 0.0)) {
      errors.Add(theta->children[i].source, IndexPath("dynamic_theta", i),
                 fmt::format("th{} must be > 0 (got {})", i + 1, Describe(theta->children[i])));
    }
  }
}

// robot.arcos {host, port | device, baud, timeout_s, command, speed}: required with
// robot.backend: arcos (refused on the others by BackendRefusals)
void ReadArcos(const MapReader& robot, bool backend_is_arcos, ArcosSpec& out) {
  ErrorList& errors = robot.errors();
  const TreeNode* node = robot.Get("arcos");
  if (node == nullptr) {
    if (backend_is_arcos)
      errors.Add(robot.node().source, robot.Path("arcos"),
                 "missing required key (robot.backend is arcos)");
    return;
  }
  if (!backend_is_arcos) return;
  const MapReader arcos(errors, *node, robot.Path("arcos"), KnownKeys<ArcosSpec>());
  if (!arcos.ok()) return;
  // a serial port instead of TCP
  if (const TreeNode* device = arcos.Get("device")) {
    if (const auto text = AsString(errors, *device, arcos.Path("device"))) {
      if (text->empty()) {
        errors.Add(device->source, arcos.Path("device"), "must not be empty (got \"\")");
      } else {
        out.device = *text;
      }
    }
    for (const char* tcp : {"host", "port"}) {
      if (const TreeNode* n = arcos.Get(tcp)) {
        errors.Add(n->source, arcos.Path(tcp),
                   fmt::format("not used with a serial device (got {})", Describe(*n)));
      }
    }
  }
  if (const TreeNode* baud = arcos.Get("baud")) {
    if (arcos.Get("device") == nullptr) {
      errors.Add(baud->source, arcos.Path("baud"),
                 fmt::format("only with a serial device (got {})", Describe(*baud)));
    } else if (const auto value = AsWholeNumber(errors, *baud, arcos.Path("baud"), 1, 1000000)) {
      if (*value != 9600 && *value != 19200 && *value != 38400 && *value != 57600 &&
          *value != 115200) {
        errors.Add(baud->source, arcos.Path("baud"),
                   fmt::format("must be one of 9600, 19200, 38400, 57600, 115200 (got {})",
                               Describe(*baud)));
      } else {
        out.baud = *value;
      }
    }
  }
  if (const TreeNode* host = arcos.Get("host")) {
    if (const auto text = AsString(errors, *host, arcos.Path("host"))) {
      if (text->empty()) {
        errors.Add(host->source, arcos.Path("host"), "must not be empty (got \"\")");
      } else {
        out.host = *text;
      }
    }
  }
  ReadNumbersOf(arcos, out);  // port, timeout_s, command, speed, clock
}

// robot.firmware: `ideal`, or a map overriding the model's ramps and caps. A real robot
// (arcos) gets the map sent as SETA/SETRA/SETV/SETRV; it cannot be made ideal.
void ReadFirmware(const MapReader& robot, std::optional<BackendType> backend, FirmwareSpec& out) {
  ErrorList& errors = robot.errors();
  const TreeNode* node = robot.Get("firmware");
  if (node == nullptr && backend == BackendType::kDynamic) {
    // the identified model was measured through its robot's firmware: its lag holds the ramps
    // already, so by default only the caps sit in front of it (docs/identify.md)
    out.limits.trans_accel_mps2 = out.limits.trans_decel_mps2 = INFINITY;
    out.limits.rot_accel_radps2 = out.limits.rot_decel_radps2 = INFINITY;
    return;
  }
  if (node == nullptr) return;
  const std::string path = robot.Path("firmware");
  if (node->kind == Kind::kScalar) {
    if (node->text != "ideal") {
      errors.Add(node->source, path,
                 fmt::format("expected ideal or a map of {} (got {})",
                             fmt::join(KnownKeys<FirmwareLimits>(), ", "), Describe(*node)));
    } else if (backend && !IsSimulated(*backend)) {
      errors.Add(node->source, path,
                 fmt::format("a real robot's firmware always ramps: ideal is for simulated "
                             "backends only (got ideal with robot.backend: {})",
                             BackendName(*backend)));
    } else {
      out.ideal = true;
    }
    return;
  }
  const MapReader map(errors, *node, path, KnownKeys<FirmwareLimits>());
  if (!map.ok()) return;
  out.given = true;
  ReadNumbersOf(map, out.limits);
}

// robot.backend's value, when it names a backend
std::optional<BackendType> NamedBackend(const TreeNode& root) {
  const TreeNode* robot = root.kind == Kind::kMap ? root.Find("robot") : nullptr;
  const TreeNode* backend =
      robot != nullptr && robot->kind == Kind::kMap ? robot->Find("backend") : nullptr;
  if (backend == nullptr || backend->kind != Kind::kScalar) return std::nullopt;
  for (const BackendTraits& traits : kBackendTraits) {
    if (backend->text == traits.name) return traits.type;
  }
  return std::nullopt;
}

void ReadRobot(const MapReader& robot, const std::filesystem::path& scenario_file,
               yaml_read::ModelCache* models, RobotSpec& out) {
  ErrorList& errors = robot.errors();
  bool backend_known = false;
  if (const TreeNode* node = robot.Require("backend")) {
    std::vector<std::pair<std::string_view, BackendType>> names;
    for (const BackendTraits& traits : kBackendTraits) names.emplace_back(traits.name, traits.type);
    if (const auto backend = AsOneOf<BackendType>(errors, *node, robot.Path("backend"), names)) {
      out.backend = *backend;
      backend_known = true;
    }
  }
  ReadArcos(robot, backend_known && out.backend == BackendType::kArcos, out.arcos);
  // initial_pose, sensors, bullet (a map the backend refuses was taken out of the tree)
  ReadNumbersOf(robot, out);
  if (const TreeNode* node = robot.Get("firmware_accel_limits")) {
    errors.Add(node->source, robot.Path("firmware_accel_limits"),
               fmt::format("replaced by robot.firmware: the real firmware's ramps and caps are "
                           "the default on every backend; write `firmware: ideal` for none, or "
                           "a map of trans_accel_mps2, rot_accel_radps2, ... to change them "
                           "(got {})",
                           Describe(*node)));
  }
  if (const auto model = ReadPath(robot, "model", true, scenario_file)) {
    out.model_file = model->absolute;
    // read and parsed once per cache (a study's runs share their model)
    const std::string key = model->absolute.string() + '\n' + model->display;
    const auto cached = models != nullptr ? models->find(key) : yaml_read::ModelCache::iterator{};
    yaml_read::ParsedModel fresh;
    if (models == nullptr || cached == models->end()) {
      ErrorList parse_errors;
      if (const auto text = yaml_read::ReadTextFile(model->absolute, fresh.why)) {
        fresh.tree = yaml_read::ParseYaml(*text, model->display, parse_errors);
      }
      fresh.errors = std::move(parse_errors.errors());
    }
    const yaml_read::ParsedModel& parsed =
        models == nullptr         ? fresh
        : cached != models->end() ? cached->second
                                  : models->emplace(key, std::move(fresh)).first->second;
    for (const ConfigError& e : parsed.errors) errors.errors().push_back(e);
    if (!parsed.why.empty()) {
      errors.Add(robot.Get("model")->source, robot.Path("model"),
                 fmt::format("cannot read {}: {} (got {})", model->display, parsed.why,
                             Describe(*robot.Get("model"))));
    } else if (parsed.tree) {
      ReadModel(*parsed.tree, errors, out.model);
      // MuJoCo's contact friction is the same in every direction along the floor
      const TreeNode* lateral = parsed.tree->kind == TreeNode::Kind::kMap
                                    ? parsed.tree->Find("wheel_lateral_friction")
                                    : nullptr;
      if (backend_known && out.backend == BackendType::kMujoco && lateral != nullptr &&
          out.model.wheel_lateral_friction != out.model.wheel_friction) {
        errors.Add(lateral->source, "wheel_lateral_friction",
                   fmt::format("must equal wheel_friction ({}) with robot.backend: mujoco, "
                               "whose contact friction is isotropic (got {})",
                               out.model.wheel_friction, Describe(*lateral)));
      }
    }
  }
  // the velocity model: robot.dynamic.theta, else the model file's (th1, th2, th4, th6 > 0:
  // positive masses and time constants)
  const TreeNode* dynamic = robot.Get("dynamic");
  const TreeNode* theta =
      dynamic != nullptr && dynamic->kind == Kind::kMap ? dynamic->Find("theta") : nullptr;
  if (theta == nullptr) out.dynamic.theta = out.model.dynamic_theta;
  if (theta != nullptr && theta->kind == Kind::kList && theta->children.size() == 6) {
    for (const int i : {0, 1, 3, 5}) {
      if (!(out.dynamic.theta[static_cast<std::size_t>(i)] > 0.0)) {
        errors.Add(theta->children[static_cast<std::size_t>(i)].source,
                   IndexPath(robot.Path("dynamic.theta"), static_cast<std::size_t>(i)),
                   fmt::format("th{} must be > 0 (got {})", i + 1,
                               Describe(theta->children[static_cast<std::size_t>(i)])));
      }
    }
  }
  out.firmware.limits = out.model.firmware;
  ReadFirmware(robot, backend_known ? std::optional(out.backend) : std::nullopt, out.firmware);
}

// knots [[t_s, v_mps, w_radps], ...]: first at 0, non-decreasing, at most two per time
void ReadKnots(ErrorList& errors, const TreeNode& node, const std::string& path,
               std::vector<VelocityKnot>& out) {
  if (node.kind != Kind::kList) {
    errors.Add(node.source, path,
               fmt::format("expected a list of [t_s, v_mps, w_radps] (got {})", Describe(node)));
    return;
  }
  if (node.children.empty()) {
    errors.Add(node.source, path, "expected at least one knot (got an empty list)");
    return;
  }
  std::optional<double> last_t;
  std::string last_text;
  int same_time = 0;
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    const TreeNode& item = node.children[i];
    const auto values = AsNumberList(errors, item, IndexPath(path, i), 3, Bound::kAny);
    if (!values) continue;
    const double t = (*values)[0];
    const std::string t_path = IndexPath(IndexPath(path, i), 0);
    const Source& t_source = item.children[0].source;
    if (i == 0 && t != 0.0) {
      errors.Add(t_source, t_path,
                 fmt::format("the first knot must be at t = 0 (got {})", item.children[0].text));
    } else if (last_t && t < *last_t) {
      errors.Add(t_source, t_path,
                 fmt::format("times must be non-decreasing (got {} after {})",
                             item.children[0].text, last_text));
    } else if (last_t && t == *last_t && ++same_time >= 2) {
      errors.Add(t_source, t_path,
                 fmt::format("at most two knots may share a time (got a third at {})",
                             item.children[0].text));
    }
    if (!last_t || t != *last_t) same_time = 0;
    last_t = t;
    last_text = item.children[0].text;
    out.push_back(VelocityKnot{t, (*values)[1], (*values)[2]});
  }
}

// waypoints [[x, y], ...]: at least two, consecutive ones distinct
void ReadWaypoints(ErrorList& errors, const TreeNode& node, const std::string& path,
                   std::vector<Eigen::Vector2d>& out) {
  if (node.kind != Kind::kList) {
    errors.Add(node.source, path,
               fmt::format("expected a list of [x_m, y_m] points (got {})", Describe(node)));
    return;
  }
  if (node.children.size() < 2) {
    errors.Add(node.source, path,
               fmt::format("expected at least 2 points (got {})", Items(node.children.size())));
  }
  std::optional<Eigen::Vector2d> last;
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    const TreeNode& item = node.children[i];
    const auto values = AsNumberList(errors, item, IndexPath(path, i), 2, Bound::kAny);
    if (!values) {
      last.reset();
      continue;
    }
    const Eigen::Vector2d point((*values)[0], (*values)[1]);
    // within 1000 km of the origin: beyond, the spline's arithmetic loses its metres
    if (!(point.cwiseAbs().maxCoeff() <= kMaxWaypointCoordinateM)) {
      errors.Add(item.source, IndexPath(path, i),
                 fmt::format("each coordinate must be in [-1e+06, 1e+06] m (got [{}, {}])",
                             item.children[0].text, item.children[1].text));
      last.reset();
      continue;
    }
    if (last && point == *last) {
      errors.Add(item.source, IndexPath(path, i),
                 fmt::format("consecutive points must be distinct (got [{}, {}] twice)",
                             item.children[0].text, item.children[1].text));
    }
    last = point;
    out.push_back(point);
  }
}

// the name of a reference type (its YamlNames)
std::string_view ReferenceTypeName(ReferenceType type) {
  for (const auto& [name, value] : YamlNames(ReferenceType{})) {
    if (value == type) return name;
  }
  return "";
}

// the keys each reference type uses (besides `type`)
std::vector<std::string_view> ReferenceKeys(ReferenceType type) {
  return yaml_read::KeysOfType<ReferenceSpec>("", ReferenceTypeName(type));
}

// a path family's ranges: what the generator needs of them (the archive read the numbers)
bool CheckPathFamily(const MapReader& ref, const TreeNode& node, const PathFamily& f) {
  ErrorList& errors = ref.errors();
  const std::size_t before = errors.errors().size();
  const auto at = [&](std::string_view key) {
    for (std::size_t i = 0; i < node.keys.size(); ++i) {
      if (node.keys[i] == key) return node.children[i].source;
    }
    return node.source;
  };
  const std::string path = ref.Path("path_family");
  const auto range = [&](std::string_view key, const std::array<double, 2>& v, double max) {
    if (v[0] > v[1] || v[1] > max) {
      errors.Add(at(key), fmt::format("{}.{}", path, key),
                 fmt::format("must be [min, max] with min <= max <= {:g} (got [{:g}, {:g}])", max,
                             v[0], v[1]));
    }
  };
  range("leg_m", f.leg_m, 1000.0);
  range("turn_deg", f.turn_deg, 179.0);
  range("change_deg", f.change_deg, 89.0);
  return errors.errors().size() == before;
}

// frequencies_hz: at least one, each > 0, distinct (the Nyquist bound needs the period: below)
void ReadFrequencies(ErrorList& errors, const TreeNode& node, const std::string& path,
                     std::vector<double>& out) {
  constexpr std::size_t kMaxFrequencies = 1000;
  if (node.kind != Kind::kList || node.children.empty() || node.children.size() > kMaxFrequencies) {
    errors.Add(
        node.source, path,
        fmt::format("expected a list of 1 to {} frequencies (got {})", kMaxFrequencies,
                    node.kind == Kind::kList ? Items(node.children.size()) : Describe(node)));
    return;
  }
  for (std::size_t i = 0; i < node.children.size(); ++i) {
    const TreeNode& item = node.children[i];
    const auto f = AsNumber(errors, item, IndexPath(path, i), Bound::kPositive);
    if (!f) continue;
    if (std::find(out.begin(), out.end(), *f) != out.end()) {
      errors.Add(item.source, IndexPath(path, i),
                 fmt::format("a frequency twice (got {})", Describe(item)));
      continue;
    }
    out.push_back(*f);
  }
}

void ReadReference(const MapReader& ref, const std::filesystem::path& scenario_file,
                   ReferenceSpec& out) {
  ErrorList& errors = ref.errors();
  const std::size_t errors_before = errors.errors().size();
  std::optional<ReferenceType> type;
  if (const TreeNode* node = ref.Require("type")) {
    type = AsOneOf<ReferenceType>(errors, *node, ref.Path("type"), YamlNames(ReferenceType{}));
    if (type) out.type = *type;
  }
  // keys of another type are errors; with no valid type every known key is checked
  const auto used = [&](ReferenceType owner) { return !type || *type == owner; };
  if (type) {
    const auto own = ReferenceKeys(*type);
    for (const ReferenceType other : {ReferenceType::kVelocityProfile, ReferenceType::kWaypoints,
                                      ReferenceType::kCsv, ReferenceType::kMultisine}) {
      if (other == *type) continue;
      for (const std::string_view key : ReferenceKeys(other)) {
        if (std::find(own.begin(), own.end(), key) != own.end()) continue;
        for (std::size_t i = 0; i < ref.node().keys.size(); ++i) {
          if (ref.node().keys[i] != key) continue;
          errors.Add(ref.node().key_sources[i], ref.Path(key),
                     fmt::format("not used by reference type {}", ReferenceTypeName(*type)));
        }
      }
    }
  }
  const bool is_type_known = type.has_value();
  const auto required = [&](ReferenceType owner, std::string_view key) {
    return is_type_known && *type == owner ? ref.Require(key) : ref.Get(key);
  };

  // the numbers and maps of the file's type (of every type while it is unknown): initial_pose;
  // v_max_mps, ..., ds_m (0.1 mm .. 1 m: finer asks the planner for more samples than a path
  // needs), leg_spacing_m
  ReadNumbersOf(ref, out, is_type_known ? ReferenceTypeName(*type) : std::string_view{});
  if (used(ReferenceType::kVelocityProfile)) {
    if (const TreeNode* knots = required(ReferenceType::kVelocityProfile, "knots")) {
      ReadKnots(errors, *knots, ref.Path("knots"), out.knots);
    }
  }
  if (used(ReferenceType::kWaypoints)) {
    // the waypoints are given, or drawn from a family of paths (read above, with the numbers)
    const TreeNode* family = ref.Get("path_family");
    if (family != nullptr && ref.Get("waypoints_m") != nullptr) {
      errors.Add(
          family->source, ref.Path("path_family"),
          fmt::format("give waypoints_m or path_family, not both (waypoints_m at {}:{})",
                      ref.Get("waypoints_m")->source.line, ref.Get("waypoints_m")->source.column));
    } else if (family != nullptr) {
      if (out.path_family && CheckPathFamily(ref, *family, *out.path_family)) {
        out.waypoints_m = PathFamilyWaypoints(*out.path_family);
      }
    } else if (const TreeNode* points = required(ReferenceType::kWaypoints, "waypoints_m")) {
      ReadWaypoints(errors, *points, ref.Path("waypoints_m"), out.waypoints_m);
    }
    // what the planner itself demands (the spacing of the points, the plan's size), where the
    // keys above hold no error of their own
    if (errors.errors().size() == errors_before && is_type_known &&
        *type == ReferenceType::kWaypoints) {
      if (const auto problem = CheckPlannerInput(out.waypoints_m, out.limits)) {
        const TreeNode* points = ref.Get("waypoints_m");
        const TreeNode* at = ref.Get(problem->key);
        std::string path = ref.Path(problem->key);
        if (problem->key == "waypoints_m" && points != nullptr && problem->index &&
            *problem->index < points->children.size()) {
          at = &points->children[*problem->index];
          path = IndexPath(path, *problem->index);
        } else if (at == nullptr) {
          // a default value or the family's points: the waypoints' own key
          const char* key = points != nullptr ? "waypoints_m" : "path_family";
          at = ref.Get(key);
          path = ref.Path(key);
        }
        if (at != nullptr) errors.Add(at->source, path, problem->message);
      }
    }
  }
  if (used(ReferenceType::kMultisine)) {
    if (const TreeNode* f = required(ReferenceType::kMultisine, "frequencies_hz")) {
      ReadFrequencies(errors, *f, ref.Path("frequencies_hz"), out.multisine.frequencies_hz);
    }
  }
  if (used(ReferenceType::kCsv)) {
    const bool csv = is_type_known && *type == ReferenceType::kCsv;
    if (const auto file = ReadPath(ref, "file", csv, scenario_file)) {
      out.file = file->absolute;
      std::string why;
      const auto text = yaml_read::ReadTextFile(file->absolute, why);
      if (!text) {
        errors.Add(ref.Get("file")->source, ref.Path("file"),
                   fmt::format("cannot read {}: {} (got {})", file->display, why,
                               Describe(*ref.Get("file"))));
      } else {
        out.table = yaml_read::ReadReferenceCsv(*text, file->display, errors);
      }
    }
  }
}

void ReadController(const MapReader& ctl, ControllerConfig& out) {
  ErrorList& errors = ctl.errors();
  if (const TreeNode* node = ctl.Require("type")) {
    if (const auto type = yaml_read::AsControlLaw(errors, *node, ctl.Path("type"))) {
      out.type = *type;
    }
  }

  ReadNumbersOf(ctl, out);  // period_s, d_m, ke, k, K, boundary_layer, integral_init, limits
  if (const TreeNode* node = ctl.Get("integral_init")) {
    // s(0) = 0 divides e(0) by ke
    // (a ke that failed to read keeps its default, > 0)
    if (out.integral_init == IntegralInit::kCancelInitialError &&
        !(out.ke[0] > 0.0 && out.ke[1] > 0.0)) {
      errors.Add(node->source, ctl.Path("integral_init"),
                 fmt::format("cancel_initial_error needs ke > 0 on both channels (got ke = [{}, "
                             "{}])",
                             out.ke[0], out.ke[1]));
    }
  }
}

// a YAML value as JSON, for a Python law's keyword arguments: a plain scalar that reads as a
// whole number is an int, one that reads as a number a float, true/false a bool; a quoted one
// and anything else a string; lists and maps as such
nlohmann::json ToJson(ErrorList& errors, const TreeNode& node, const std::string& path) {
  switch (node.kind) {
    case Kind::kNull:
      return nullptr;
    case Kind::kScalar: {
      if (!node.plain) return node.text;
      if (node.text == "true" || node.text == "false") return node.text == "true";
      std::int64_t whole = 0;
      const char* end = node.text.data() + node.text.size();
      if (const auto [at, ec] = std::from_chars(node.text.data(), end, whole);
          ec == std::errc() && at == end) {
        return whole;
      }
      double value = 0.0;
      switch (yaml_read::ParseNumber(node.text, value)) {
        case yaml_read::NumberParse::kOk:
          return value;
        case yaml_read::NumberParse::kNotFinite:
          errors.Add(node.source, path, fmt::format("must be finite (got {})", Describe(node)));
          return nullptr;
        case yaml_read::NumberParse::kNotANumber:
          break;
      }
      return node.text;
    }
    case Kind::kList: {
      nlohmann::json list = nlohmann::json::array();
      for (std::size_t i = 0; i < node.children.size(); ++i) {
        list.push_back(ToJson(errors, node.children[i], IndexPath(path, i)));
      }
      return list;
    }
    case Kind::kMap: {
      nlohmann::json map = nlohmann::json::object();
      for (std::size_t i = 0; i < node.keys.size(); ++i) {
        map[node.keys[i]] = ToJson(errors, node.children[i], JoinPath(path, node.keys[i]));
      }
      return map;
    }
  }
  return nullptr;
}

// a Python identifier: a class name, a keyword argument
bool IsPythonName(std::string_view text) {
  auto letter = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  return !text.empty() && letter(text.front()) &&
         std::all_of(text.begin(), text.end(),
                     [&](char c) { return letter(c) || (c >= '0' && c <= '9'); });
}

// a law's `params`: a map (keyed by Python names, for a Python law's keyword arguments), as JSON
std::optional<std::string> ReadLawParams(const MapReader& law, bool python_names) {
  ErrorList& errors = law.errors();
  const TreeNode* p = law.Get("params");
  if (p == nullptr) return std::nullopt;
  const std::string path = law.Path("params");
  if (p->kind != Kind::kMap) {
    errors.Add(p->source, path,
               fmt::format("expected a map of {} (got {})",
                           python_names ? "keyword arguments" : "parameters", Describe(*p)));
    return std::nullopt;
  }
  for (std::size_t i = 0; python_names && i < p->keys.size(); ++i) {
    if (!IsPythonName(p->keys[i])) {
      errors.Add(p->key_sources[i], JoinPath(path, p->keys[i]),
                 fmt::format("a keyword argument must be a Python name (got {})", p->keys[i]));
    }
  }
  try {
    return ToJson(errors, *p, path).dump();
  } catch (const nlohmann::json::type_error&) {  // the one error dump has: text not UTF-8
    errors.Add(p->source, path, "holds text that is not valid UTF-8");
    return std::nullopt;
  }
}

// the map `key` of a law from outside (controller.python, controller.plugin), or nullptr; an
// error when the controller's type is the law's (`chosen`) and the map is missing
const TreeNode* LawMap(const MapReader& ctl, std::string_view key, bool chosen,
                       std::string_view needs) {
  const TreeNode* node = ctl.Get(key);
  if (const TreeNode* type = ctl.Get("type"); node == nullptr && chosen && type != nullptr) {
    ctl.errors().Add(type->source, ctl.Path("type"),
                     fmt::format("type {0} needs the law's controller.{0}: {1} (got no "
                                 "controller.{0})",
                                 key, needs));
  }
  return node;
}

// the longest controller.python.timeout_s: about 11 days, far beyond any run's period
constexpr double kMaxLawTimeoutS = 1e6;

// controller.python: the module (a file that exists), the class (a Python name), its keyword
// arguments (a map keyed by Python names), the interpreter and the timeout. `chosen`: the
// controller's type is python, which needs the map
void ReadPythonLaw(const MapReader& ctl, const std::filesystem::path& scenario_file, bool chosen,
                   std::optional<PythonLawSpec>& out) {
  ErrorList& errors = ctl.errors();
  const TreeNode* node = LawMap(ctl, "python", chosen, "{module, class}");
  if (node == nullptr) return;
  const MapReader py(errors, *node, ctl.Path("python"), KnownKeys<PythonLawSpec>());
  if (!py.ok()) return;
  PythonLawSpec spec;
  if (const auto module = ReadPath(py, "module", true, scenario_file)) {
    spec.module = module->absolute;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(module->absolute, ec)) {
      errors.Add(
          py.Get("module")->source, py.Path("module"),
          fmt::format("no such file: {} (got {})", module->display, Describe(*py.Get("module"))));
    }
  }
  if (const TreeNode* c = py.Require("class")) {
    if (const auto name = AsString(errors, *c, py.Path("class"))) {
      if (IsPythonName(*name)) {
        spec.class_name = *name;
      } else {
        errors.Add(c->source, py.Path("class"),
                   fmt::format("expected a Python class name (got {})", Describe(*c)));
      }
    }
  }
  if (const auto params = ReadLawParams(py, /*python_names=*/true)) spec.params_json = *params;
  if (const TreeNode* i = py.Get("interpreter")) {
    if (const auto text = AsString(errors, *i, py.Path("interpreter"))) {
      if (text->empty()) {
        errors.Add(i->source, py.Path("interpreter"), "must not be empty (got \"\")");
      } else {
        // a name is looked up on PATH; a path is relative to the scenario
        spec.interpreter = text->find('/') == std::string::npos
                               ? *text
                               : Resolve(scenario_file, *text).absolute.string();
      }
    }
  }
  ReadNumbersOf(py, spec);  // timeout_s
  if (const TreeNode* t = py.Get("timeout_s"); t != nullptr && spec.timeout_s > kMaxLawTimeoutS) {
    errors.Add(t->source, py.Path("timeout_s"),
               fmt::format("must be at most {:g} s (got {})", kMaxLawTimeoutS, Describe(*t)));
  }
  out = std::move(spec);
}

// controller.plugin: the library (a path, or a name on the plugin search path) that loads as a
// plugin of this ABI, and its params. `chosen`: the controller's type is plugin
void ReadPluginLaw(const MapReader& ctl, const std::filesystem::path& scenario_file, bool chosen,
                   std::optional<PluginLawSpec>& out) {
  ErrorList& errors = ctl.errors();
  const TreeNode* node = LawMap(ctl, "plugin", chosen, "{library}");
  if (node == nullptr) return;
  const MapReader plugin(errors, *node, ctl.Path("plugin"), KnownKeys<PluginLawSpec>());
  if (!plugin.ok()) return;
  PluginLawSpec spec;
  bool library_ok = false;
  if (const TreeNode* lib = plugin.Require("library")) {
    const std::string path = plugin.Path("library");
    if (const auto text = AsString(errors, *lib, path)) {
      if (text->empty()) {
        errors.Add(lib->source, path, "must not be empty (got \"\")");
      } else if (text->find('/') != std::string::npos) {
        spec.library = Resolve(scenario_file, *text).absolute;
        library_ok = true;
      } else if (const auto found = FindLawPlugin(*text)) {
        spec.library = *found;
        library_ok = true;
      } else {
        std::vector<std::string> folders;
        for (const auto& f : LawPluginSearchPath()) folders.push_back(f.string());
        errors.Add(lib->source, path,
                   fmt::format("no plugin {}.so in {} (got {})", *text, fmt::join(folders, ", "),
                               Describe(*lib)));
      }
      std::string why;
      if (library_ok && LoadLawPlugin(spec.library, why) == nullptr) {
        errors.Add(lib->source, path,
                   fmt::format("{}: {} (got {})", spec.library.string(), why, Describe(*lib)));
      }
    }
  }
  if (const auto params = ReadLawParams(plugin, /*python_names=*/false)) spec.params_json = *params;
  out = std::move(spec);
}

// what the controller is given as the pose, and how the odometry fuses the gyro
void ReadFeedback(const MapReader& ctl, Scenario& out) {
  ErrorList& errors = ctl.errors();
  if (const TreeNode* node = ctl.Get("feedback")) {
    if (const auto feedback = AsOneOf<FeedbackSource>(errors, *node, ctl.Path("feedback"),
                                                      YamlNames(FeedbackSource{}))) {
      out.feedback = *feedback;
    }
  }
  if (const TreeNode* node = ctl.Get("odometry")) {
    const MapReader odometry(errors, *node, ctl.Path("odometry"),
                             KnownKeys<Scenario>("controller.odometry"));
    if (odometry.ok() &&
        ReadNumber(odometry, "gyro_weight", out.odometry_gyro_weight, Bound::kNonNegative) &&
        out.odometry_gyro_weight > 1.0) {
      const TreeNode* w = odometry.Get("gyro_weight");
      errors.Add(w->source, odometry.Path("gyro_weight"),
                 fmt::format("must be in [0, 1] (got {})", Describe(*w)));
    }
  }
}

// snapshots {times_s | every_s, camera, size_px}; times checked against the run's duration
// when it is valid
void ReadSnapshots(const TreeNode& node, std::optional<double> duration_s, ErrorList& errors,
                   SnapshotSpec& out) {
  const MapReader map(errors, node, "snapshots", KnownKeys<SnapshotSpec>());
  if (!map.ok()) return;
  const TreeNode* times = map.Get("times_s");
  const TreeNode* every = map.Get("every_s");
  if (times != nullptr && every != nullptr) {
    errors.Add(every->source, map.Path("every_s"),
               fmt::format("give times_s or every_s, not both (got every_s: {} with times_s)",
                           Describe(*every)));
  } else if (times == nullptr && every == nullptr) {
    errors.Add(node.source, "snapshots", "expected times_s or every_s (got neither)");
  }
  if (times != nullptr) {
    const std::string path = map.Path("times_s");
    if (times->kind != Kind::kList) {
      errors.Add(times->source, path,
                 fmt::format("expected a list of times (got {})", Describe(*times)));
    } else if (times->children.empty()) {
      errors.Add(times->source, path, "expected at least one time (got an empty list)");
    }
    for (std::size_t i = 0; times->kind == Kind::kList && i < times->children.size(); ++i) {
      const TreeNode& item = times->children[i];
      const auto t = AsNumber(errors, item, IndexPath(path, i));
      if (!t) continue;
      if (*t < 0.0 || (duration_s && *t > *duration_s)) {
        errors.Add(item.source, IndexPath(path, i),
                   duration_s ? fmt::format("must be in [0, duration_s = {}] (got {})", *duration_s,
                                            Describe(item))
                              : fmt::format("must be >= 0 (got {})", Describe(item)));
        continue;
      }
      out.times_s.push_back(*t);
    }
  }
  ReadNumbersOf(map, out);  // every_s
  // each image takes ~15 ms and a file: at most kMaxSnapshots of them
  const double images = every != nullptr && out.every_s > 0.0 && duration_s
                            ? std::floor(*duration_s / out.every_s) + 1.0
                            : static_cast<double>(out.times_s.size());
  if (images > kMaxSnapshots) {
    const TreeNode* n = every != nullptr ? every : times;
    errors.Add(n->source, map.Path(every != nullptr ? "every_s" : "times_s"),
               fmt::format("asks for {:.6g} images, more than {} (got {})", images, kMaxSnapshots,
                           Describe(*n)));
  }
  if (const TreeNode* camera = map.Get("camera")) {
    const std::string path = map.Path("camera");
    if (camera->kind == Kind::kMap) {
      out.camera = SnapshotCamera::kFree;
      const MapReader free(errors, *camera, path, KnownKeys<SnapshotSpec>("camera"));
      std::optional<std::vector<double>> eye, target;
      if (const TreeNode* n = free.Require("eye_m")) {
        eye = AsNumberList(errors, *n, free.Path("eye_m"), 3, Bound::kAny);
      }
      if (const TreeNode* n = free.Require("target_m")) {
        target = AsNumberList(errors, *n, free.Path("target_m"), 3, Bound::kAny);
      }
      if (eye) out.eye_m = Eigen::Vector3d((*eye)[0], (*eye)[1], (*eye)[2]);
      if (target) out.target_m = Eigen::Vector3d((*target)[0], (*target)[1], (*target)[2]);
      if (eye && target && out.eye_m == out.target_m) {
        const TreeNode* n = free.Get("target_m");
        errors.Add(n->source, free.Path("target_m"),
                   fmt::format("must differ from eye_m (got [{}, {}, {}] for both)",
                               n->children[0].text, n->children[1].text, n->children[2].text));
      }
      double fov_deg = RadToDeg(out.fov_rad);
      if (free.Get("fov_deg") != nullptr && ReadNumber(free, "fov_deg", fov_deg)) {
        if (fov_deg > 0.0 && fov_deg < 180.0) {
          out.fov_rad = DegToRad(fov_deg);
        } else {
          const TreeNode* n = free.Get("fov_deg");
          errors.Add(n->source, free.Path("fov_deg"),
                     fmt::format("must be in (0, 180) (got {})", Describe(*n)));
        }
      }
    } else if (camera->kind == Kind::kScalar) {
      if (const auto preset = AsEnum<SnapshotCamera>(
              errors, *camera, path,
              {{"top", SnapshotCamera::kTop}, {"chase", SnapshotCamera::kChase}})) {
        out.camera = *preset;
      }
    } else {
      errors.Add(camera->source, path,
                 fmt::format("expected top, chase or a map {{eye_m, target_m, fov_deg}} (got {})",
                             Describe(*camera)));
    }
  }
  if (const TreeNode* size = map.Get("size_px")) {
    const std::string path = map.Path("size_px");
    if (size->kind != Kind::kList || size->children.size() != 2) {
      errors.Add(
          size->source, path,
          fmt::format("expected a list of 2 numbers [width, height] (got {})",
                      size->kind == Kind::kList ? Items(size->children.size()) : Describe(*size)));
    } else {
      const auto w = AsWholeNumber(errors, size->children[0], IndexPath(path, 0), 16, 8192);
      const auto h = AsWholeNumber(errors, size->children[1], IndexPath(path, 1), 16, 8192);
      if (w) out.size_px[0] = *w;
      if (h) out.size_px[1] = *h;
    }
  }
}

// takes the key at a dotted `path` out of the tree, each copy of it (a key written twice is
// reported as such, and neither copy is read)
void Erase(TreeNode& root, std::string_view path) {
  TreeNode* map = &root;
  for (std::size_t at = 0;;) {
    if (map->kind != Kind::kMap) return;
    const std::size_t dot = path.find('.', at);
    const std::string_view key =
        path.substr(at, dot == std::string_view::npos ? path.npos : dot - at);
    if (dot == std::string_view::npos) {
      for (std::size_t i = map->keys.size(); i-- > 0;) {
        if (map->keys[i] != key) continue;
        const auto offset = static_cast<std::ptrdiff_t>(i);
        map->keys.erase(map->keys.begin() + offset);
        map->key_sources.erase(map->key_sources.begin() + offset);
        map->children.erase(map->children.begin() + offset);
      }
      return;
    }
    const auto it = std::find(map->keys.begin(), map->keys.end(), key);
    if (it == map->keys.end()) return;
    map = &map->children[static_cast<std::size_t>(it - map->keys.begin())];
    at = dot + 1;
  }
}

void ReadScenarioKeys(const TreeNode& root, const std::filesystem::path& file,
                      yaml_read::ModelCache* models, ErrorList& errors, Scenario& out);

// the keys the backend does not take are refused by one rule (their declared `backends`) and
// taken out of what is read, so that none is read or gets a second error
void ReadScenario(const TreeNode& root, const std::filesystem::path& file,
                  yaml_read::ModelCache* models, ErrorList& errors, Scenario& out) {
  if (const std::optional<BackendType> backend = NamedBackend(root)) {
    BackendRefusals refusals(root, *backend, errors);
    Scenario probe;
    probe.Serialize(refusals);
    if (!refusals.refused.empty()) {
      TreeNode taken = root;
      for (const std::string& path : refusals.refused) Erase(taken, path);
      ReadScenarioKeys(taken, file, models, errors, out);
      return;
    }
  }
  ReadScenarioKeys(root, file, models, errors, out);
}

// What the first reads of a scenario found valid, for the checks across keys that follow.
struct ReadSoFar {
  std::optional<double> duration;    ///< duration_s, when given and valid
  bool rate_ok = false;              ///< physics_rate_hz valid (or its default)
  bool backend_ok = false;           ///< robot.backend given and valid
  bool period_ok = false;            ///< controller.period_s valid (or its default)
  const TreeNode* period = nullptr;  ///< controller.period_s as written, if it is
  std::size_t before_numbers = 0;    ///< the errors before the top level's numbers were read
};

// true when no error since `before` is at `path`
bool Clean(ErrorList& errors, std::size_t before, std::string_view path) {
  return std::none_of(errors.errors().begin() + static_cast<std::ptrdiff_t>(before),
                      errors.errors().end(),
                      [&](const ConfigError& e) { return e.key_path == path; });
}

// name and seed
void ReadRunKeys(const MapReader& top, ErrorList& errors, Scenario& out) {
  if (const TreeNode* node = top.Require("name")) {
    if (const auto name = AsString(errors, *node, "name")) {
      const bool valid = !name->empty() && std::all_of(name->begin(), name->end(), [](char c) {
        return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
               c == '_' || c == '.' || c == '-';
      });
      if (valid) {
        out.name = *name;
      } else {
        errors.Add(node->source, "name",
                   fmt::format("must match [A-Za-z0-9_.-]+ (got {})", Describe(*node)));
      }
    }
  }
  if (const TreeNode* node = top.Get("seed")) {
    if (const auto seed = AsSeed(errors, *node, "seed")) out.seed = *seed;
  }
}

// the controller's period must be a whole number of physics steps
void CheckPeriodIsWholeSteps(const MapReader& top, const ReadSoFar& read, ErrorList& errors,
                             const Scenario& out) {
  if (!read.period_ok || !read.rate_ok) return;
  const TreeNode* period_node = read.period;
  const double steps = out.controller.period_s * out.physics_rate_hz;
  const double whole = std::round(steps);
  if (whole < 1.0 || std::abs(steps - whole) > 1e-9 * steps) {
    const double step_s = 1.0 / out.physics_rate_hz;
    if (period_node != nullptr) {
      errors.Add(period_node->source, "controller.period_s",
                 fmt::format("must be a whole multiple of the physics step 1/physics_rate_hz "
                             "= {} s (got {})",
                             step_s, Describe(*period_node)));
    } else if (const TreeNode* rate = top.Get("physics_rate_hz")) {
      errors.Add(rate->source, "physics_rate_hz",
                 fmt::format("1/physics_rate_hz must divide controller.period_s = {} s (got {})",
                             out.controller.period_s, Describe(*rate)));
    }
  }
}

// in lockstep the client reads a SIP each period: the period is a whole number of SIP periods
void CheckLockstepPeriod(const MapReader& top, const ReadSoFar& read, ErrorList& errors,
                         const Scenario& out) {
  if (!read.period_ok || out.robot.backend != BackendType::kArcos ||
      out.robot.arcos.clock != ArcosClock::kLockstep) {
    return;
  }
  constexpr double kSipPeriodS = 0.1;
  const double sips = out.controller.period_s / kSipPeriodS;
  if (std::round(sips) >= 1.0 && std::abs(sips - std::round(sips)) <= 1e-9 * sips) return;
  const TreeNode* robot = top.Get("robot");
  const TreeNode* arcos = robot != nullptr ? robot->Find("arcos") : nullptr;
  const TreeNode* clock = arcos != nullptr ? arcos->Find("clock") : nullptr;
  if (clock == nullptr) return;
  errors.Add(clock->source, "robot.arcos.clock",
             fmt::format("lockstep needs controller.period_s to be a whole number of the "
                         "robot's 0.1 s SIP periods (got {} s)",
                         out.controller.period_s));
}

// a multisine is sampled by the controller's period (a sine above half its rate aliases) and
// by 10 ms knots (at most 20000 s of signal)
void CheckMultisine(const MapReader& top, const ReadSoFar& read, ErrorList& errors,
                    const Scenario& out) {
  const std::optional<double>& duration = read.duration;
  const bool period_ok = read.period_ok;
  if (out.reference.type == ReferenceType::kMultisine && period_ok) {
    const double nyquist_hz = 0.5 / out.controller.period_s;
    const TreeNode* ref = top.Get("reference");
    const TreeNode* f =
        ref != nullptr && ref->kind == Kind::kMap ? ref->Find("frequencies_hz") : nullptr;
    for (std::size_t i = 0; f != nullptr && f->kind == Kind::kList && i < f->children.size() &&
                            i < out.reference.multisine.frequencies_hz.size();
         ++i) {
      if (out.reference.multisine.frequencies_hz[i] >= nyquist_hz) {
        errors.Add(f->children[i].source, IndexPath("reference.frequencies_hz", i),
                   fmt::format("must be below 1 / (2 controller.period_s) = {:g} Hz (got {})",
                               nyquist_hz, Describe(f->children[i])));
      }
    }
  }
  // a multisine is a knot every 10 ms: at most 2e6 of them (48 MB), 20000 s of signal
  constexpr double kMaxMultisineS = 2e4;
  if (out.reference.type == ReferenceType::kMultisine && duration && *duration > kMaxMultisineS) {
    errors.Add(top.Get("duration_s")->source, "duration_s",
               fmt::format("a multisine reference is sampled every 10 ms: at most {:g} s (got {})",
                           kMaxMultisineS, Describe(*top.Get("duration_s"))));
  }
}

// the work a run may ask for (docs/limits.md): its rows are kept in memory, its steps take time
void CheckRunSize(const MapReader& top, const ReadSoFar& read, ErrorList& errors,
                  const Scenario& out) {
  const std::optional<double>& duration = read.duration;
  const bool period_ok = read.period_ok, rate_ok = read.rate_ok, backend_ok = read.backend_ok;
  if (duration && period_ok) {
    const double periods = *duration / out.controller.period_s;
    const double steps = *duration * out.physics_rate_hz;
    const TreeNode* node = top.Get("duration_s");
    if (periods > kMaxRunPeriods) {
      errors.Add(
          node->source, "duration_s",
          fmt::format("duration_s / controller.period_s = {:.6g} periods, more than the {:g} "
                      "a run keeps (got {})",
                      periods, kMaxRunPeriods, Describe(*node)));
    } else if (rate_ok && steps > kMaxPhysicsSteps &&
               !(backend_ok && !IsSimulated(out.robot.backend))) {
      errors.Add(node->source, "duration_s",
                 fmt::format("duration_s x physics_rate_hz = {:.6g} physics steps, more than the "
                             "{:g} a run may take (got {})",
                             steps, kMaxPhysicsSteps, Describe(*node)));
    }
  }
}

// disturbances and parameter errors, checked against the robot, the run and the controller
void ReadDisturbanceKeys(const MapReader& top, const ReadSoFar& read, ErrorList& errors,
                         Scenario& out) {
  const std::optional<double>& duration = read.duration;
  const bool period_ok = read.period_ok, backend_ok = read.backend_ok;
  yaml_read::DisturbanceContext context;
  if (backend_ok) context.backend = out.robot.backend;
  context.duration_s = duration;
  if (period_ok) context.period_s = out.controller.period_s;
  context.model = out.robot.model;
  context.d_m = out.controller.d_m;
  // a real robot (arcos) reports its pose, not encoder ticks (physics_rate_hz, the odometry's
  // keys and what would be injected are refused by ReadScenario, and not here)
  if (backend_ok && !IsSimulated(out.robot.backend)) {
    if (const TreeNode* ctl = top.Get("controller"); ctl != nullptr && ctl->kind == Kind::kMap) {
      const TreeNode* fb = ctl->Find("feedback");
      if (fb != nullptr && out.feedback == FeedbackSource::kOdometry) {
        errors.Add(fb->source, "controller.feedback",
                   fmt::format("robot.backend: {} reports the robot's own pose, not encoder "
                               "ticks: only ground_truth (the reported pose) or none is possible "
                               "(got odometry)",
                               BackendName(out.robot.backend)));
      }
    }
  }
  if (const TreeNode* node = top.Get("disturbances")) {
    yaml_read::ReadDisturbances(*node, context, errors, out.disturbances);
  }
  if (const TreeNode* node = top.Get("parameter_errors")) {
    yaml_read::ReadParameterErrors(*node, context, errors, out.parameter_errors);
  }
}

void ReadScenarioKeys(const TreeNode& root, const std::filesystem::path& file,
                      yaml_read::ModelCache* models, ErrorList& errors, Scenario& out) {
  const MapReader top(errors, root, "", KnownKeys<Scenario>());
  if (!top.ok()) return;
  ReadSoFar read;
  ReadRunKeys(top, errors, out);
  // duration_s, physics_rate_hz (1 Hz .. 100 kHz: the plant's step count per period must stay
  // a sane whole number), divergence_Lh_e_m, and the maps limits, formation (in degrees on
  // input) and metrics
  read.before_numbers = errors.errors().size();
  ReadNumbersOf(top, out);
  if (top.Get("duration_s") != nullptr && Clean(errors, read.before_numbers, "duration_s")) {
    read.duration = out.duration_s;
  }
  read.rate_ok = Clean(errors, read.before_numbers, "physics_rate_hz");

  // the robot and its model file
  if (const TreeNode* node = top.Require("robot")) {
    const MapReader robot(errors, *node, "robot", KnownKeys<Scenario>("robot"));
    if (robot.ok()) {
      const std::size_t before = errors.errors().size();
      ReadRobot(robot, file, models, out.robot);
      read.backend_ok = robot.Get("backend") != nullptr && Clean(errors, before, "robot.backend");
    }
  }

  // the reference
  if (const TreeNode* node = top.Require("reference")) {
    const MapReader ref(errors, *node, "reference", KnownKeys<Scenario>("reference"));
    if (ref.ok()) ReadReference(ref, file, out.reference);
  }

  // the controller and where its feedback comes from
  if (const TreeNode* node = top.Require("controller")) {
    const MapReader ctl(errors, *node, "controller", KnownKeys<Scenario>("controller"));
    if (ctl.ok()) {
      const std::size_t before = errors.errors().size();
      ReadController(ctl, out.controller);
      ReadPythonLaw(ctl, file, out.controller.type == kPythonLawType, out.python_law);
      ReadPluginLaw(ctl, file, out.controller.type == kPluginLawType, out.plugin_law);
      ReadFeedback(ctl, out);
      read.period = ctl.Get("period_s");
      read.period_ok = read.period == nullptr || Clean(errors, before, "controller.period_s");
    }
  }

  // a file that names no physics rate gets its backend's
  if (top.Get("physics_rate_hz") == nullptr) out.physics_rate_hz = DefaultPhysicsRateHz(out);
  CheckPeriodIsWholeSteps(top, read, errors, out);
  CheckLockstepPeriod(top, read, errors, out);
  CheckMultisine(top, read, errors, out);
  if (read.duration) out.reference.end_s = *read.duration;
  CheckRunSize(top, read, errors, out);
  ReadDisturbanceKeys(top, read, errors, out);

  // metrics (read with the top level's numbers): a transient as long as the run leaves no
  // window to measure
  if (const TreeNode* node = top.Get("metrics"); node != nullptr && node->kind == Kind::kMap) {
    const TreeNode* t = node->Find("transient_s");
    if (t != nullptr && read.duration &&
        Clean(errors, read.before_numbers, "metrics.transient_s") &&
        !(out.metrics.transient_s < *read.duration)) {
      errors.Add(
          t->source, "metrics.transient_s",
          fmt::format("must be below duration_s = {} (got {})", *read.duration, Describe(*t)));
    }
  }

  // snapshots
  if (const TreeNode* node = top.Get("snapshots")) {
    out.snapshots.emplace();
    ReadSnapshots(*node, read.duration, errors, *out.snapshots);
  }

  // output
  if (const TreeNode* node = top.Get("output")) {
    const MapReader output(errors, *node, "output", KnownKeys<OutputSpec>());
    if (output.ok()) {
      if (const auto dir = ReadPath(output, "dir", false, file)) out.output.dir = dir->absolute;
    }
  }
}

// the defaults of the schema's fixed-size lists, for overrides such as controller.k[1]=0.2
yaml_read::ListDefaults MakeListDefaults() {
  Scenario probe;
  yaml_read::ListDefaultsArchive archive;
  probe.Serialize(archive);
  return std::move(archive.defaults);
}

// replaces the scalar at a key path of maps, if it is there
void SetScalar(TreeNode& root, std::initializer_list<std::string_view> path, std::string text) {
  TreeNode* node = &root;
  for (std::string_view key : path) {
    node = node->Find(key);
    if (node == nullptr) return;
  }
  if (node->kind == TreeNode::Kind::kScalar) {
    node->text = std::move(text);
    node->plain = false;
  }
}

// errors in file order: the scenario first, then the files it names, then the overrides
void SortErrors(std::vector<ConfigError>& errors, const std::string& scenario_file) {
  std::map<std::string, int> rank{{scenario_file, 0}, {"--set", 1 << 30}};
  for (const ConfigError& e : errors) rank.emplace(e.file, static_cast<int>(rank.size()));
  std::stable_sort(errors.begin(), errors.end(), [&](const ConfigError& a, const ConfigError& b) {
    return std::tuple(rank[a.file], a.line, a.column) < std::tuple(rank[b.file], b.line, b.column);
  });
}

}  // namespace

LoadResult LoadScenarioFromString(std::string_view yaml, const std::filesystem::path& file,
                                  const std::vector<std::string>& overrides) {
  // the i-th override is line i of "--set"; its value starts after the '='
  std::vector<yaml_read::PlacedOverride> placed;
  for (std::size_t i = 0; i < overrides.size(); ++i) {
    const Source at{"--set", static_cast<int>(i) + 1, 1};
    Source value_at = at;
    if (const std::size_t eq = overrides[i].find('='); eq != std::string::npos) {
      value_at.column = static_cast<int>(eq) + 2;
    }
    placed.push_back({overrides[i], at, value_at});
  }
  return yaml_read::LoadScenarioWithPlacedOverrides(yaml, file, placed);
}

namespace yaml_read {

namespace {

// a parsed scenario with its overrides applied, validated; `errors` holds the parse's
void LoadTree(TreeNode& tree, const std::filesystem::path& file,
              const std::vector<PlacedOverride>& overrides, ModelCache* models, bool emit,
              ErrorList& errors, LoadResult& result) {
  // overrides go into the tree before anything is validated
  const ListDefaults list_defaults = MakeListDefaults();
  for (const PlacedOverride& o : overrides) ApplyPlacedOverride(o, list_defaults, tree, errors);
  Scenario scenario;
  scenario.file = std::filesystem::absolute(file).lexically_normal();
  ReadScenario(tree, file, models, errors, scenario);
  if (errors.empty()) {
    // the record names its files by absolute path, so it loads again from anywhere
    SetScalar(tree, {"robot", "model"}, scenario.robot.model_file.string());
    if (scenario.reference.type == ReferenceType::kCsv) {
      SetScalar(tree, {"reference", "file"}, scenario.reference.file.string());
    }
    result.scenario = std::move(scenario);
    // ... and states every number it used, defaults included
    if (emit) {
      ExplicitDefaults defaults(tree, result.scenario->robot.backend);
      result.scenario->Serialize(defaults);
    }
  }
  if (emit) result.effective_yaml = EmitYaml(tree);
}

}  // namespace

std::optional<TreeNode> LoadYamlFile(const std::filesystem::path& file, ErrorList& errors) {
  std::string why;
  const auto text = ReadTextFile(file, why);
  if (!text) {
    errors.Add({file.string(), 1, 1}, "", fmt::format("cannot read file: {}", why));
    return std::nullopt;
  }
  return ParseYaml(*text, file.string(), errors);
}

LoadResult LoadScenarioWithPlacedOverrides(std::string_view yaml, const std::filesystem::path& file,
                                           const std::vector<PlacedOverride>& overrides) {
  LoadResult result;
  ErrorList errors;
  const std::string file_name = file.string();
  if (auto tree = ParseYaml(yaml, file_name, errors)) {
    LoadTree(*tree, file, overrides, nullptr, true, errors, result);
  }
  result.errors = std::move(errors.errors());
  SortErrors(result.errors, file_name);
  return result;
}

LoadResult CheckParsedScenario(TreeNode tree, const std::filesystem::path& file,
                               const std::vector<PlacedOverride>& overrides, ModelCache& models) {
  LoadResult result;
  ErrorList errors;
  LoadTree(tree, file, overrides, &models, false, errors, result);
  result.errors = std::move(errors.errors());
  SortErrors(result.errors, file.string());
  return result;
}

}  // namespace yaml_read

std::string ScenarioKeysMarkdown() {
  Scenario probe;
  yaml_read::MarkdownArchive archive(true);
  probe.Serialize(archive);
  return "| key | type, unit | default | rule |\n|---|---|---|---|\n" + archive.rows;
}

std::string ModelKeysMarkdown() {
  RobotModel probe;
  yaml_read::MarkdownArchive archive(false);
  probe.Serialize(archive);
  return "| key | type, unit | rule |\n|---|---|---|\n" + archive.rows;
}

LoadResult LoadScenario(const std::filesystem::path& file,
                        const std::vector<std::string>& overrides) {
  std::string why;
  const auto text = yaml_read::ReadTextFile(file, why);
  if (!text) {
    LoadResult result;
    result.errors.push_back(
        ConfigError{file.string(), 1, 1, "", fmt::format("cannot read file: {}", why)});
    return result;
  }
  return LoadScenarioFromString(*text, file, overrides);
}

}  // namespace twistbench
