#pragma once
/// Internal to sim/scenario: what the files of the disturbance types (one per file in this
/// folder, gathered by the generated `DisturbanceKinds()`) share.

#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "controller/types.hpp"
#include "sim/scenario/disturbance_kind.hpp"

namespace twistbench::disturbances {

// Each type's file defines its `const DisturbanceKind& <Type>Kind()` here; the table of them,
// DisturbanceKinds(), is generated from the file names (sim/CMakeLists.txt).

/// Lists a type's values by name: each type's struct declares
/// `template <typename List> void ListValues(List& list) const`, calling `list(name, member)` per
/// member, and its kind's `.values` is `ValuesOf<ItsStruct>`.
class ValueList {
 public:
  void operator()(std::string_view name, double value) { out_.push_back({name, {value}}); }
  void operator()(std::string_view name, int value) {
    out_.push_back({name, {static_cast<double>(value)}});
  }
  template <typename E>
  requires std::is_enum_v<E>
  void operator()(std::string_view name, E value) {
    out_.push_back({name, {static_cast<double>(static_cast<std::underlying_type_t<E>>(value))}});
  }
  template <int N>
  void operator()(std::string_view name, const Eigen::Matrix<double, N, 1>& value) {
    out_.push_back({name, std::vector<double>(value.data(), value.data() + N)});
  }
  void operator()(std::string_view name, const Pose2& pose) {
    out_.push_back({name, {pose.x_m, pose.y_m, pose.theta_rad}});
  }
  void operator()(std::string_view name, const std::vector<Eigen::Vector2d>& points) {
    NamedValue value{name, {}};
    for (const Eigen::Vector2d& p : points)
      value.numbers.insert(value.numbers.end(), {p.x(), p.y()});
    out_.push_back(std::move(value));
  }
  std::vector<NamedValue> Take() { return std::move(out_); }

 private:
  std::vector<NamedValue> out_;
};

template <typename T>
std::vector<NamedValue> ValuesOf(const DisturbanceSpec& spec) {
  ValueList list;
  spec.Values<T>().ListValues(list);
  return list.Take();
}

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
