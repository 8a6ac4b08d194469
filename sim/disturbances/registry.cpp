#include <array>
#include <cmath>

#include "controller/check.hpp"
#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/scenario/disturbance.hpp"

namespace twistbench {

// DisturbanceKinds() is generated from the folder's files (sim/CMakeLists.txt).

const DisturbanceKind& KindOf(DisturbanceType type) {
  for (const DisturbanceKind* kind : DisturbanceKinds()) {
    if (kind->type == type) return *kind;
  }
  TB_DEMAND(false && "every DisturbanceType has a kind in DisturbanceKinds()");
  return *DisturbanceKinds().front();
}

Eigen::Vector2d Rotated(double theta_rad, const Eigen::Vector2d& v) {
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  return Eigen::Vector2d(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

const char* DisturbanceTypeName(DisturbanceType type) { return KindOf(type).name; }

bool IsPhysicsOnly(DisturbanceType type) { return KindOf(type).physics_only; }

bool IsNoOp(const DisturbanceSpec& spec) {
  const DisturbanceKind& kind = KindOf(spec.type);
  return kind.is_no_op != nullptr && kind.is_no_op(spec);
}

std::vector<schema::Meta> OwnKeys(const DisturbanceKind& kind) {
  std::vector<schema::Meta> keys;
  if (kind.schema == nullptr) return keys;
  for (const schema::Meta& meta : kind.schema()) {
    if (meta.only.empty() || meta.only == kind.name) keys.push_back(meta);
  }
  return keys;
}

std::vector<std::string_view> DisturbanceKeys(const DisturbanceKind& kind) {
  std::vector<std::string_view> keys;
  if (kind.window != WindowKeys::kTerrain) keys = {"start_s", "duration_s"};
  if (kind.wheel) keys.emplace_back("wheel");
  for (const schema::Meta& meta : OwnKeys(kind)) keys.push_back(meta.key);
  return keys;
}

std::vector<NamedValue> DisturbanceValues(const DisturbanceSpec& spec) {
  const DisturbanceKind& kind = KindOf(spec.type);
  if (kind.values == nullptr || !spec.values.has_value()) return {};
  return kind.values(spec);
}

}  // namespace twistbench
