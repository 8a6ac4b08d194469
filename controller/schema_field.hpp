#pragma once
/// The struct is the schema (issue #11, docs/extending.md): a config struct declares each of its
/// keys once, in a `template <typename Archive> void Serialize(Archive& a)` member that visits a
/// `Field` per key (its YAML key, unit, the rule its value keeps, a one-line doc) in the order
/// of the file's keys. Archives (sim/scenario/schema_archive.hpp) list the keys and read them,
/// so that the known-key list and the bound are written nowhere else. No YAML here.

#include <string_view>

namespace twistbench::schema {

/// The rule a number (or each number of a list) keeps.
enum class Rule { kAny, kPositive, kNonNegative, kIn };

/// What a key is: everything but its value.
struct Meta {
  std::string_view key;        ///< as written in YAML
  std::string_view unit = "";  ///< SI unit, "" for a pure number
  Rule rule = Rule::kAny;
  double lo = 0.0, hi = 0.0;   ///< the closed range of Rule::kIn
  std::string_view doc = "";   ///< one line
};

/// A key and the member it fills.
template <typename T>
struct Field {
  Meta meta;
  T* value;
};

template <typename T>
constexpr Field<T> F(T& value, Meta meta) {
  return {meta, &value};
}

}  // namespace twistbench::schema
