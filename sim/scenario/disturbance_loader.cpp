#include "sim/scenario/disturbance_loader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "sim/scenario/loader_helpers.hpp"

namespace twistbench::scenario_internal {
namespace {

using Kind = TreeNode::Kind;

constexpr double kMinPolygonArea_m2 = 1e-6;

constexpr DisturbanceType kAllTypes[] = {
    DisturbanceType::kForce,
    DisturbanceType::kTorque,
    DisturbanceType::kFrictionPatch,
    DisturbanceType::kRamp,
    DisturbanceType::kBump,
    DisturbanceType::kPayload,
    DisturbanceType::kMotorTorqueScale,
    DisturbanceType::kMotorFailure,
    DisturbanceType::kMotorDeadZone,
    DisturbanceType::kBacklash,
    DisturbanceType::kCommandDelay,
    DisturbanceType::kCommandDrop,
    DisturbanceType::kVelocityInput,
    DisturbanceType::kEncoderNoise,
    DisturbanceType::kEncoderSlip,
    DisturbanceType::kOdometryNoise,
    DisturbanceType::kGyroBias,
    DisturbanceType::kGyroDrift,
};

// terrain geometry is built once, before the run
bool IsStatic(DisturbanceType type) {
  return type == DisturbanceType::kRamp || type == DisturbanceType::kBump;
}

// the keys each type uses, besides `type` and `stream`
std::vector<std::string_view> TypeKeys(DisturbanceType type) {
  switch (type) {
    case DisturbanceType::kForce:
      return {"start_s",    "duration_s", "profile",      "frame",     "force_n",
              "impulse_ns", "point_m",    "frequency_hz", "phase_deg", "cutoff_hz"};
    case DisturbanceType::kTorque:
      return {"start_s",     "duration_s",   "profile",   "frame",    "torque_nm",
              "impulse_nms", "frequency_hz", "phase_deg", "cutoff_hz"};
    case DisturbanceType::kFrictionPatch:
      return {"start_s", "duration_s", "polygon_m", "friction", "lateral_friction"};
    case DisturbanceType::kRamp:
      return {"at_m", "heading_deg", "width_m", "height_m", "run_m", "top_m"};
    case DisturbanceType::kBump:
      return {"at_m", "heading_deg", "length_m", "width_m", "height_m"};
    case DisturbanceType::kPayload:
      return {"start_s", "duration_s", "mass_kg", "offset_m"};
    case DisturbanceType::kMotorTorqueScale:
      return {"start_s", "duration_s", "wheel", "scale"};
    case DisturbanceType::kMotorFailure:
      return {"start_s", "duration_s", "wheel"};
    case DisturbanceType::kMotorDeadZone:
      return {"start_s", "duration_s", "wheel", "dead_zone_v"};
    case DisturbanceType::kBacklash:
      return {"start_s", "duration_s", "wheel", "backlash_deg"};
    case DisturbanceType::kCommandDelay:
      return {"start_s", "duration_s", "periods", "jitter_s"};
    case DisturbanceType::kCommandDrop:
      return {"start_s", "duration_s", "probability"};
    case DisturbanceType::kVelocityInput:
      return {"start_s",         "duration_s",        "v_bias_mps",   "w_bias_radps",
              "v_amplitude_mps", "w_amplitude_radps", "frequency_hz", "phase_deg"};
    case DisturbanceType::kEncoderNoise:
      return {"start_s", "duration_s", "wheel", "std_ticks"};
    case DisturbanceType::kEncoderSlip:
      return {"start_s", "duration_s", "wheel", "fraction"};
    case DisturbanceType::kOdometryNoise:
      return {"start_s", "duration_s", "wheel", "std_fraction"};
    case DisturbanceType::kGyroBias:
      return {"start_s", "duration_s", "bias_radps"};
    case DisturbanceType::kGyroDrift:
      return {"start_s", "duration_s", "drift_radps_per_s"};
  }
  return {};
}

// every key of every type, for the unknown-key check and its suggestions
std::vector<std::string_view> AllKeys() {
  std::vector<std::string_view> keys = {"type", "stream"};
  for (const DisturbanceType type : kAllTypes) {
    for (const std::string_view key : TypeKeys(type)) {
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
    }
  }
  return keys;
}

const char* ProfileName(Profile profile) {
  switch (profile) {
    case Profile::kImpulse:
      return "impulse";
    case Profile::kPulse:
      return "pulse";
    case Profile::kConstant:
      return "constant";
    case Profile::kSine:
      return "sine";
    case Profile::kRandom:
      return "random";
  }
  return "";
}

// reports `key` of the map, where it is written, with `message`
void AtKey(const MapReader& map, std::string_view key, const std::string& message) {
  const TreeNode& node = map.node();
  for (std::size_t i = 0; i < node.keys.size(); ++i) {
    if (node.keys[i] != key) continue;
    map.errors().Add(node.key_sources[i], map.Path(key), message);
    return;
  }
}

// a list of n numbers into `out`; reported missing when required and absent
template <int N>
void ReadVector(const MapReader& map, std::string_view key, bool required,
                Eigen::Matrix<double, N, 1>& out, Bound bound = Bound::kAny) {
  const TreeNode* node = required ? map.Require(key) : map.Get(key);
  if (node == nullptr) return;
  const auto values =
      AsNumberList(map.errors(), *node, map.Path(key), static_cast<std::size_t>(N), bound);
  if (!values) return;
  for (int i = 0; i < N; ++i) out[i] = (*values)[static_cast<std::size_t>(i)];
}

// a required number in [lo, hi] (or [lo, hi) when `open_hi`)
void RequireInRange(const MapReader& map, std::string_view key, double lo, double hi, bool open_hi,
                    double& out) {
  const TreeNode* node = map.Require(key);
  if (node == nullptr) return;
  const auto value = AsNumber(map.errors(), *node, map.Path(key));
  if (!value) return;
  if (!(*value >= lo && (open_hi ? *value < hi : *value <= hi))) {
    map.errors().Add(
        node->source, map.Path(key),
        fmt::format("must be in [{}, {}{} (got {})", lo, hi, open_hi ? ")" : "]", Describe(*node)));
    return;
  }
  out = *value;
}

// an angle in degrees on input, radians in `out`
void ReadDegrees(const MapReader& map, std::string_view key, double& out_rad) {
  double deg = 0.0;
  if (map.Get(key) != nullptr && ReadNumber(map, key, deg)) out_rad = DegToRad(deg);
}

// start_s in [0, duration of the run), and duration_s > 0 when `with_duration`
void ReadWindow(const MapReader& map, const DisturbanceContext& context, bool with_duration,
                DisturbanceSpec& spec) {
  if (const TreeNode* node = map.Get("start_s")) {
    if (const auto start =
            AsNumber(map.errors(), *node, map.Path("start_s"), Bound::kNonNegative)) {
      spec.start_s = *start;
      if (context.duration_s && *start >= *context.duration_s) {
        map.errors().Add(node->source, map.Path("start_s"),
                         fmt::format("starts after the run ends at {} s (got {})",
                                     *context.duration_s, Describe(*node)));
      }
    }
  }
  if (with_duration) ReadNumber(map, "duration_s", spec.duration_s, Bound::kPositive);
}

// the keys each profile of a force or torque uses among the profile-dependent ones
bool ProfileUses(Profile profile, std::string_view key, bool impulse_key, bool vector_key) {
  if (impulse_key) return profile == Profile::kImpulse;
  if (vector_key) return profile != Profile::kImpulse;
  if (key == "duration_s") return profile != Profile::kImpulse;
  if (key == "frequency_hz" || key == "phase_deg") return profile == Profile::kSine;
  if (key == "cutoff_hz") return profile == Profile::kRandom;
  return true;
}

// force or torque: profile, frame, vector (and point of application for a force)
void ReadForceOrTorque(const MapReader& map, const DisturbanceContext& context, bool is_force,
                       DisturbanceSpec& spec) {
  ErrorList& errors = map.errors();
  const std::string_view vector_key = is_force ? "force_n" : "torque_nm";
  const std::string_view impulse_key = is_force ? "impulse_ns" : "impulse_nms";
  std::optional<Profile> profile = Profile::kConstant;
  if (const TreeNode* node = map.Get("profile")) {
    profile = AsEnum<Profile>(errors, *node, map.Path("profile"),
                              {{"impulse", Profile::kImpulse},
                               {"pulse", Profile::kPulse},
                               {"constant", Profile::kConstant},
                               {"sine", Profile::kSine},
                               {"random", Profile::kRandom}});
    if (profile) spec.profile = *profile;
  }
  // keys of another profile
  if (profile) {
    for (const std::string_view key :
         {vector_key, impulse_key, std::string_view("duration_s"), std::string_view("frequency_hz"),
          std::string_view("phase_deg"), std::string_view("cutoff_hz")}) {
      if (map.Get(key) == nullptr ||
          ProfileUses(*profile, key, key == impulse_key, key == vector_key)) {
        continue;
      }
      AtKey(map, key,
            key == "duration_s"
                ? std::string("not used by profile impulse, which acts once at start_s")
                : fmt::format("not used by profile {}", ProfileName(*profile)));
    }
  }
  const bool impulse = profile == Profile::kImpulse;
  ReadWindow(map, context, !impulse, spec);
  if (profile == Profile::kPulse && map.Get("duration_s") == nullptr) {
    errors.Add(map.node().source, map.Path("duration_s"), "missing required key for profile pulse");
  }

  // the vector: an impulse, or a force or torque (a standard deviation when random)
  if (!profile) {
    ReadVector(map, vector_key, false, spec.vector);
    ReadVector(map, impulse_key, false, spec.vector);
  } else {
    ReadVector(map, impulse ? impulse_key : vector_key, true, spec.vector,
               profile == Profile::kRandom ? Bound::kNonNegative : Bound::kAny);
  }
  if (const TreeNode* node = map.Get("frame")) {
    if (const auto frame = AsEnum<DisturbanceFrame>(
            errors, *node, map.Path("frame"),
            {{"world", DisturbanceFrame::kWorld}, {"body", DisturbanceFrame::kBody}})) {
      spec.frame = *frame;
    }
  }
  if (is_force) ReadVector(map, "point_m", false, spec.point_m);

  // profile parameters
  if (profile == Profile::kSine) {
    if (const auto f = RequireNumber(map, "frequency_hz", Bound::kPositive)) spec.frequency_hz = *f;
  } else if (!profile) {
    ReadNumber(map, "frequency_hz", spec.frequency_hz, Bound::kPositive);
  }
  if (!profile || profile == Profile::kSine) ReadDegrees(map, "phase_deg", spec.phase_rad);
  if (!profile || profile == Profile::kRandom) {
    ReadNumber(map, "cutoff_hz", spec.cutoff_hz, Bound::kPositive);
  }
}

// twice the signed area of triangle (a, b, c)
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// true when segments pq and rs share a point (touching included)
bool SegmentsMeet(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r,
                  const Eigen::Vector2d& s) {
  const auto sign = [](double v) { return (v > 0.0) - (v < 0.0); };
  const int d1 = sign(Cross(p, q, r));
  const int d2 = sign(Cross(p, q, s));
  const int d3 = sign(Cross(r, s, p));
  const int d4 = sign(Cross(r, s, q));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  // a collinear end point on the other segment
  const auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
           std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
  };
  return (d1 == 0 && on(p, q, r)) || (d2 == 0 && on(p, q, s)) || (d3 == 0 && on(r, s, p)) ||
         (d4 == 0 && on(r, s, q));
}

// a polygon [[x, y], ...]: at least 3 points, consecutive ones distinct, simple, with area
void ReadPolygon(ErrorList& errors, const TreeNode& node, const std::string& path,
                 std::vector<Eigen::Vector2d>& out) {
  if (node.kind != Kind::kList) {
    errors.Add(node.source, path,
               fmt::format("expected a list of [x_m, y_m] points (got {})", Describe(node)));
    return;
  }
  const std::size_t n = node.children.size();
  if (n < 3) {
    errors.Add(node.source, path, fmt::format("expected at least 3 points (got {})", Items(n)));
    return;
  }
  bool points_ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    const auto values = AsNumberList(errors, node.children[i], IndexPath(path, i), 2, Bound::kAny);
    if (!values) {
      points_ok = false;
      continue;
    }
    out.emplace_back((*values)[0], (*values)[1]);
  }
  if (!points_ok) return;

  // consecutive points distinct, the last and the first included
  bool distinct = true;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t next = (i + 1) % n;
    if (out[i] != out[next]) continue;
    const TreeNode& item = node.children[next];
    errors.Add(item.source, IndexPath(path, next),
               fmt::format("consecutive points must be distinct (got [{}, {}] twice)",
                           item.children[0].text, item.children[1].text));
    distinct = false;
  }
  if (!distinct) return;

  // edges that are not neighbours must not meet
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      if (!SegmentsMeet(out[i], out[i + 1], out[j], out[(j + 1) % n])) continue;
      errors.Add(node.source, path,
                 fmt::format("must not intersect itself (got edge {}-{} meeting edge {}-{})", i,
                             i + 1, j, (j + 1) % n));
      return;
    }
  }

  // shoelace area
  double twice_area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = out[i];
    const Eigen::Vector2d& b = out[(i + 1) % n];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  const double area = std::abs(twice_area) / 2.0;
  if (area < kMinPolygonArea_m2) {
    errors.Add(node.source, path,
               fmt::format("region is degenerate: its area is below 1e-6 m^2 (got {} m^2)", area));
  }
}

void ReadWheel(const MapReader& map, DisturbanceSpec& spec) {
  const TreeNode* node = map.Get("wheel");
  if (node == nullptr) return;
  if (const auto wheel = AsEnum<WheelSelect>(map.errors(), *node, map.Path("wheel"),
                                             {{"right", WheelSelect::kRight},
                                              {"left", WheelSelect::kLeft},
                                              {"both", WheelSelect::kBoth}})) {
    spec.wheel = *wheel;
  }
}

// the parameters of each type (the window and `wheel` included)
void ReadTypeKeys(const MapReader& map, const DisturbanceContext& context, DisturbanceSpec& spec) {
  ErrorList& errors = map.errors();
  if (spec.type == DisturbanceType::kForce || spec.type == DisturbanceType::kTorque) {
    ReadForceOrTorque(map, context, spec.type == DisturbanceType::kForce, spec);
    return;
  }
  if (!IsStatic(spec.type)) ReadWindow(map, context, true, spec);
  ReadWheel(map, spec);
  const auto positive = [&](std::string_view key, double& out) {
    if (const auto value = RequireNumber(map, key, Bound::kPositive)) out = *value;
  };
  const auto non_negative = [&](std::string_view key, double& out) {
    if (const auto value = RequireNumber(map, key, Bound::kNonNegative)) out = *value;
  };
  const auto any = [&](std::string_view key, double& out) {
    if (const auto value = RequireNumber(map, key, Bound::kAny)) out = *value;
  };
  const auto at = [&](DisturbanceSpec& s) {
    Eigen::Vector2d at_m(s.pose.x_m, s.pose.y_m);
    ReadVector(map, "at_m", true, at_m);
    s.pose.x_m = at_m.x();
    s.pose.y_m = at_m.y();
    ReadDegrees(map, "heading_deg", s.pose.theta_rad);
  };
  switch (spec.type) {
    case DisturbanceType::kForce:
    case DisturbanceType::kTorque:
      break;
    case DisturbanceType::kFrictionPatch:
      if (const TreeNode* node = map.Require("polygon_m")) {
        ReadPolygon(errors, *node, map.Path("polygon_m"), spec.polygon_m);
      }
      positive("friction", spec.friction);
      ReadNumber(map, "lateral_friction", spec.lateral_friction, Bound::kPositive);
      break;
    case DisturbanceType::kRamp:
      at(spec);
      positive("width_m", spec.width_m);
      positive("height_m", spec.height_m);
      positive("run_m", spec.run_m);
      ReadNumber(map, "top_m", spec.length_m, Bound::kNonNegative);
      break;
    case DisturbanceType::kBump:
      at(spec);
      positive("length_m", spec.length_m);
      positive("width_m", spec.width_m);
      positive("height_m", spec.height_m);
      break;
    case DisturbanceType::kPayload:
      positive("mass_kg", spec.mass_kg);
      ReadVector(map, "offset_m", false, spec.offset_m);
      break;
    case DisturbanceType::kMotorTorqueScale:
      non_negative("scale", spec.scale);
      break;
    case DisturbanceType::kMotorFailure:
      break;
    case DisturbanceType::kMotorDeadZone:
      non_negative("dead_zone_v", spec.dead_zone_v);
      break;
    case DisturbanceType::kBacklash:
      if (const auto deg = RequireNumber(map, "backlash_deg", Bound::kNonNegative)) {
        spec.backlash_rad = DegToRad(*deg);
      }
      break;
    case DisturbanceType::kCommandDelay:
      if (const TreeNode* node = map.Require("periods")) {
        if (const auto periods = AsSeed(errors, *node, map.Path("periods"))) {
          if (*periods > static_cast<std::uint64_t>(INT_MAX)) {
            errors.Add(node->source, map.Path("periods"),
                       fmt::format("must be below 2^31 (got {})", Describe(*node)));
          } else {
            spec.delay_periods = static_cast<int>(*periods);
          }
        }
      }
      if (const TreeNode* node = map.Get("jitter_s")) {
        if (ReadNumber(map, "jitter_s", spec.jitter_s, Bound::kNonNegative) && context.period_s &&
            spec.jitter_s >= *context.period_s) {
          errors.Add(node->source, map.Path("jitter_s"),
                     fmt::format("must be < controller.period_s = {} s (got {})", *context.period_s,
                                 Describe(*node)));
        }
      }
      break;
    case DisturbanceType::kCommandDrop:
      RequireInRange(map, "probability", 0.0, 1.0, false, spec.probability);
      break;
    case DisturbanceType::kVelocityInput:
      ReadNumber(map, "v_bias_mps", spec.v_bias_mps);
      ReadNumber(map, "w_bias_radps", spec.w_bias_radps);
      ReadNumber(map, "v_amplitude_mps", spec.v_amplitude_mps, Bound::kNonNegative);
      ReadNumber(map, "w_amplitude_radps", spec.w_amplitude_radps, Bound::kNonNegative);
      ReadNumber(map, "frequency_hz", spec.frequency_hz, Bound::kPositive);
      ReadDegrees(map, "phase_deg", spec.phase_rad);
      // a sinusoid needs its frequency
      if (map.Get("frequency_hz") == nullptr &&
          (spec.v_amplitude_mps != 0.0 || spec.w_amplitude_radps != 0.0)) {
        errors.Add(map.node().source, map.Path("frequency_hz"),
                   "missing required key when an amplitude is not 0");
      }
      break;
    case DisturbanceType::kEncoderNoise:
      non_negative("std_ticks", spec.std_ticks);
      break;
    case DisturbanceType::kEncoderSlip:
      RequireInRange(map, "fraction", 0.0, 1.0, true, spec.slip_fraction);
      break;
    case DisturbanceType::kOdometryNoise:
      non_negative("std_fraction", spec.std_fraction);
      break;
    case DisturbanceType::kGyroBias:
      any("bias_radps", spec.bias_radps);
      break;
    case DisturbanceType::kGyroDrift:
      any("drift_radps_per_s", spec.drift_radps_per_s);
      break;
  }
}

// one entry of the list; its stream is the hash of its text (`seen` counts identical texts)
void ReadEntry(const TreeNode& node, std::size_t index, const DisturbanceContext& context,
               ErrorList& errors, std::map<std::uint64_t, int>& seen,
               std::vector<DisturbanceSpec>& out) {
  const MapReader map(errors, node, IndexPath("disturbances", index), AllKeys());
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
  const auto type =
      AsEnum<DisturbanceType>(errors, *type_node, map.Path("type"),
                              {{"force", DisturbanceType::kForce},
                               {"torque", DisturbanceType::kTorque},
                               {"friction_patch", DisturbanceType::kFrictionPatch},
                               {"ramp", DisturbanceType::kRamp},
                               {"bump", DisturbanceType::kBump},
                               {"payload", DisturbanceType::kPayload},
                               {"motor_torque_scale", DisturbanceType::kMotorTorqueScale},
                               {"motor_failure", DisturbanceType::kMotorFailure},
                               {"motor_dead_zone", DisturbanceType::kMotorDeadZone},
                               {"backlash", DisturbanceType::kBacklash},
                               {"command_delay", DisturbanceType::kCommandDelay},
                               {"command_drop", DisturbanceType::kCommandDrop},
                               {"velocity_input", DisturbanceType::kVelocityInput},
                               {"encoder_noise", DisturbanceType::kEncoderNoise},
                               {"encoder_slip", DisturbanceType::kEncoderSlip},
                               {"odometry_noise", DisturbanceType::kOdometryNoise},
                               {"gyro_bias", DisturbanceType::kGyroBias},
                               {"gyro_drift", DisturbanceType::kGyroDrift}});
  if (!type) return;
  spec.type = *type;

  // physics on the kinematic backend
  if (IsPhysicsOnly(spec.type) && context.backend == BackendType::kKinematic) {
    errors.Add(type_node->source, map.Path("type"), "needs robot.backend: bullet (got kinematic)");
  }

  // keys of another type; static terrain has no window
  const auto own = TypeKeys(spec.type);
  for (const std::string_view key : AllKeys()) {
    if (key == "type" || key == "stream" || map.Get(key) == nullptr) continue;
    if (std::find(own.begin(), own.end(), key) != own.end()) continue;
    if (IsStatic(spec.type) && (key == "start_s" || key == "duration_s")) {
      AtKey(map, key,
            fmt::format("terrain geometry is there for the whole run (got {})",
                        Describe(*map.Get(key))));
    } else {
      AtKey(map, key, fmt::format("not used by type {}", DisturbanceTypeName(spec.type)));
    }
  }

  ReadTypeKeys(map, context, spec);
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
  // the chassis, whose mass the error changes, is the robot less its wheels and caster
  const RobotModel& model = context.model;
  const double chassis_kg = model.mass_kg - 2.0 * model.wheel_mass_kg - model.caster_mass_kg;
  struct Parameter {
    std::string_view key;
    std::optional<ParameterError>& field;
    std::string_view absolute_key;  // empty: relative only
    bool physics_only;
    double believed;
  };
  const Parameter parameters[] = {
      {"wheel_radius", out.wheel_radius, "absolute_m", false, model.geometry.wheel_radius_m},
      {"track", out.track, "absolute_m", false, model.geometry.track_m},
      {"mass", out.mass, "absolute_kg", true, chassis_kg},
      {"inertia", out.inertia, "", true, 0.0},
      {"d", out.d, "absolute_m", false, context.d_m},
  };
  for (const Parameter& parameter : parameters) {
    const TreeNode* value = map.Get(parameter.key);
    if (value == nullptr) continue;
    const std::string path = map.Path(parameter.key);
    if (parameter.physics_only && context.backend == BackendType::kKinematic) {
      AtKey(map, parameter.key, "needs robot.backend: bullet (got kinematic)");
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
    const double limit = is_relative ? -1.0 : -parameter.believed;
    if (!(*parsed > limit)) {
      errors.Add(number.source, number_path,
                 fmt::format("must be > {} so that the plant value stays positive (got {})", limit,
                             Describe(number)));
      continue;
    }
    parameter.field = ParameterError{is_relative, *parsed};
  }
}

}  // namespace twistbench::scenario_internal
