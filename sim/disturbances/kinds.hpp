#pragma once
/// Internal to sim/disturbances: what the files of the disturbance types (one per file in this
/// folder, gathered by the generated `DisturbanceKinds()`) share.

#include <algorithm>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "controller/schema_field.hpp"
#include "controller/types.hpp"
#include "sim/config/schema_archive.hpp"
#include "sim/disturbances/disturbance_kind.hpp"

namespace twistbench::disturbances {

// Each type's file defines its `const DisturbanceKind& <Type>Kind()` here; the table of them,
// DisturbanceKinds(), is generated from the file names (sim/CMakeLists.txt).

/// Lists a type's values by name: the visit of its struct's `Serialize` (the keys of its file,
/// controller/schema_field.hpp), a member under its first key only (a force's `force_n` and
/// `impulse_ns` fill one vector), the keys of another type (`only`) left out.
class ValueArchive {
 public:
  explicit ValueArchive(std::string_view type) : type_(type) {}
  void Visit(const schema::Field<double>& f) { Add(f.meta, f.value, {*f.value}); }
  void Visit(const schema::Field<int>& f) { Add(f.meta, f.value, {static_cast<double>(*f.value)}); }
  template <schema::NamedEnum E>
  void Visit(const schema::Field<E>& f) {
    Add(f.meta, f.value, {static_cast<double>(static_cast<std::underlying_type_t<E>>(*f.value))});
  }
  template <int N>
  void Visit(const schema::Field<Eigen::Matrix<double, N, 1>>& f) {
    Add(f.meta, f.value, std::vector<double>(f.value->data(), f.value->data() + N));
  }
  void Visit(const schema::Field<std::vector<Eigen::Vector2d>>& f) {
    std::vector<double> numbers;
    for (const Eigen::Vector2d& p : *f.value) numbers.insert(numbers.end(), {p.x(), p.y()});
    Add(f.meta, f.value, std::move(numbers));
  }
  template <typename Fn>
  void Section(const schema::Meta&, Fn&&) {}
  std::vector<NamedValue> Take() { return std::move(out_); }

 private:
  void Add(const schema::Meta& meta, const void* member, std::vector<double> numbers) {
    if (!meta.only.empty() && meta.only != type_) return;
    if (std::find(members_.begin(), members_.end(), member) != members_.end()) return;
    members_.push_back(member);
    out_.push_back({meta.key, std::move(numbers)});
  }
  std::string_view type_;
  std::vector<const void*> members_;
  std::vector<NamedValue> out_;
};

/// A kind's `.values`: its struct's values by key, as held (SI units, radians).
template <typename T>
std::vector<NamedValue> ValuesOf(const DisturbanceSpec& spec) {
  T copy = spec.Values<T>();
  ValueArchive list(DisturbanceTypeName(spec.type));
  copy.Serialize(list);
  return list.Take();
}

/// A kind's `.schema`: the keys its struct's `Serialize` declares, in order.
template <typename T>
std::vector<schema::Meta> SchemaOf() {
  T probe{};
  yaml_read::MapKeys walk("");
  probe.Serialize(walk);
  return walk.metas;
}

/// A kind's `.key_rows`: the Markdown rows of its struct's keys of type `only`, with the
/// struct's defaults.
template <typename T>
std::string KeyRowsOf(std::string_view only) {
  T probe{};
  yaml_read::MarkdownArchive archive(true, only);
  probe.Serialize(archive);
  return archive.rows;
}

/// Puts a `T` with its defaults in `spec.values` and reads into it the keys its `Serialize`
/// declares, but the `ReadBy::kOwnCode` ones (which the type's reader reads after).
template <typename T>
T& ReadValues(const yaml_read::MapReader& map, DisturbanceSpec& spec) {
  T& values = spec.values.emplace<T>();
  yaml_read::ReadArchive archive(map, DisturbanceTypeName(spec.type));
  values.Serialize(archive);
  return values;
}

/// A kind's `.read` when the archive reads all of its struct's keys.
template <typename T>
void ReadDeclared(const yaml_read::MapReader& map, const yaml_read::DisturbanceContext&,
                  DisturbanceSpec& spec) {
  ReadValues<T>(map, spec);
}

/// Where static terrain stands (`ramp`, `bump`): `at_m` and `heading_deg`, declared in its
/// struct's `Serialize` by `placement.Serialize(a)` (keys of its own map, not a map of their own).
struct Placement {
  Eigen::Vector2d at_m = Eigen::Vector2d::Zero();  ///< centre on the floor (world x, y)
  double heading_rad = 0.0;                        ///< the direction of its length
  Pose2 pose() const { return {at_m.x(), at_m.y(), heading_rad}; }
  template <typename Archive>
  void Serialize(Archive& a) {
    a.Visit(schema::F(at_m, {.key = "at_m",
                             .unit = "m",
                             .doc = "centre on the floor (world x, y)",
                             .need = schema::Need::kRequired}));
    a.Visit(schema::F(heading_rad, {.key = "heading_deg",
                                    .unit = "deg",
                                    .doc = "direction of its length",
                                    .written = schema::Written::kDegrees}));
  }
};

/// While `spec` is in its window at t_s, calls `fault(DriveFaults&)` on each wheel it selects
/// (the actuator types' physics hooks).
template <typename Fault>
void FaultSelectedWheels(const DisturbanceSpec& spec, double t_s, DisturbancePhysics& physics,
                         Fault fault) {
  if (!spec.InWindow(t_s)) return;
  for (int wheel : {0, 1}) {
    if (Selects(spec.wheel, wheel)) fault(physics.Faults(wheel));
  }
}

}  // namespace twistbench::disturbances
