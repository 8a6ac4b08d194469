#include "sim/disturbances/wrench.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "sim/disturbances/kinds.hpp"
#include "sim/disturbances/reading.hpp"
#include "sim/scenario/random_stream.hpp"

namespace twistbench::yaml_read {
namespace {

// the name of a profile as written in YAML
std::string_view ProfileName(Profile profile) {
  for (const auto& [name, value] : YamlNames(Profile{})) {
    if (value == profile) return name;
  }
  return "";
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

}  // namespace

void ReadWrench(const MapReader& map, const DisturbanceContext& context, bool is_force,
                DisturbanceSpec& spec) {
  ErrorList& errors = map.errors();
  Wrench& w = disturbances::ReadValues<Wrench>(map, spec);
  const std::string_view vector_key = is_force ? "force_n" : "torque_nm";
  const std::string_view impulse_key = is_force ? "impulse_ns" : "impulse_nms";
  std::optional<Profile> profile = Profile::kConstant;
  if (const TreeNode* node = map.Get("profile")) {
    profile = AsOneOf<Profile>(errors, *node, map.Path("profile"), YamlNames(Profile{}));
    if (profile) w.profile = *profile;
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
    ReadVector(map, vector_key, false, w.vector);
    ReadVector(map, impulse_key, false, w.vector);
  } else {
    ReadVector(map, impulse ? impulse_key : vector_key, true, w.vector,
               profile == Profile::kRandom ? Bound::kNonNegative : Bound::kAny);
  }

  // profile parameters
  if (profile == Profile::kSine) {
    if (const auto f = RequireNumber(map, "frequency_hz", Bound::kPositive)) w.frequency_hz = *f;
  } else if (!profile) {
    ReadNumber(map, "frequency_hz", w.frequency_hz, Bound::kPositive);
  }
  if (!profile || profile == Profile::kSine) ReadDegrees(map, "phase_deg", w.phase_rad);
  if (!profile || profile == Profile::kRandom) {
    ReadNumber(map, "cutoff_hz", w.cutoff_hz, Bound::kPositive);
  }
}

bool WrenchIsNoOp(const DisturbanceSpec& spec) {
  return spec.Values<Wrench>().vector == Eigen::Vector3d::Zero();
}

bool WrenchActive(const DisturbanceSpec& spec, double t_s, double period_s) {
  if (spec.Values<Wrench>().profile != Profile::kImpulse) return spec.InWindow(t_s);
  return spec.start_s >= t_s && spec.start_s < t_s + period_s;
}

void WrenchPhysics(const DisturbanceSpec& spec, double t_s, PhysicsState& state,
                   DisturbancePhysics& physics, bool is_force) {
  const Wrench& s = spec.Values<Wrench>();
  const bool impulse = s.profile == Profile::kImpulse;
  if (impulse ? (state.fired || t_s < spec.start_s) : !spec.InWindow(t_s)) return;
  Eigen::Vector3d v = s.vector;
  if (s.profile == Profile::kSine) {
    v *= std::sin(2.0 * std::numbers::pi * s.frequency_hz * (t_s - spec.start_s) + s.phase_rad);
  } else if (s.profile == Profile::kRandom) {
    // first-order low-pass of white noise, stationary standard deviation `vector`
    const double a = std::exp(-2.0 * std::numbers::pi * s.cutoff_hz * physics.dt_s());
    const double b = std::sqrt(1.0 - a * a);
    for (int k = 0; k < 3; ++k) {
      state.filtered[k] = a * state.filtered[k] + b * s.vector[k] * StandardNormal(state.rng);
    }
    v = state.filtered;
  }
  if (is_force) {
    physics.PushChassis(v, s.frame, s.point_m, impulse);
  } else {
    physics.TwistChassis(v, s.frame, impulse);
  }
  state.fired = state.fired || impulse;
}

}  // namespace twistbench::yaml_read

namespace twistbench::disturbances {

DisturbanceKind WrenchKind(DisturbanceKind own) {
  own.physics_only = true;
  own.window = WindowKeys::kByProfile;
  own.schema = SchemaOf<yaml_read::Wrench>;
  own.key_rows = KeyRowsOf<yaml_read::Wrench>;
  own.values = ValuesOf<yaml_read::Wrench>;
  own.is_no_op = yaml_read::WrenchIsNoOp;
  own.active = yaml_read::WrenchActive;
  return own;
}

}  // namespace twistbench::disturbances
