#pragma once
/// Internal to sim/scenario: the archives that a struct's `Serialize` (controller/schema_field.hpp)
/// is visited with: its known keys, and a strict read of a YAML map into it with the loader's
/// messages (loader_helpers.hpp).

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "controller/schema_field.hpp"
#include "sim/scenario/loader_helpers.hpp"

namespace twistbench::scenario_internal {

/// Collects the keys a struct declares, in order.
class KeyCollector {
 public:
  template <typename T>
  void Visit(const schema::Field<T>& field) {
    keys.push_back(field.meta.key);
  }
  std::vector<std::string_view> keys;
};

/// The keys `S` declares, in order.
template <typename S>
std::vector<std::string_view> KnownKeys() {
  S probe;
  KeyCollector collector;
  probe.Serialize(collector);
  return collector.keys;
}

/// Reads each declared key present in a map, keeping its rule; an absent key keeps the
/// member's default.
class ReadArchive {
 public:
  explicit ReadArchive(const MapReader& map) : map_(map) {}

  void Visit(const schema::Field<double>& field) {
    const schema::Meta& m = field.meta;
    if (m.rule == schema::Rule::kIn) {
      ReadNumberIn(map_, m.key, *field.value, m.lo, m.hi);
    } else {
      ReadNumber(map_, m.key, *field.value, BoundOf(m.rule));
    }
  }
  template <std::size_t N>
  void Visit(const schema::Field<std::array<double, N>>& field) {
    ReadNumbers(map_, field.meta.key, *field.value, BoundOf(field.meta.rule));
  }

 private:
  static Bound BoundOf(schema::Rule rule) {
    switch (rule) {
      case schema::Rule::kPositive: return Bound::kPositive;
      case schema::Rule::kNonNegative: return Bound::kNonNegative;
      default: return Bound::kAny;
    }
  }
  const MapReader& map_;
};

/// Reads the map `node` at `path` into `out`: unknown keys reported, each declared key read.
/// False when `node` is not a map.
template <typename S>
bool ReadStruct(ErrorList& errors, const TreeNode& node, std::string path, S& out) {
  const MapReader map(errors, node, std::move(path), KnownKeys<S>());
  if (!map.ok()) return false;
  ReadArchive archive(map);
  out.Serialize(archive);
  return true;
}

}  // namespace twistbench::scenario_internal
