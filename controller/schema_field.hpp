#pragma once
/// The struct is the schema (docs/extending.md): a config struct declares each of its
/// keys once, in a `template <typename Archive> void Serialize(Archive& a)` member that visits a
/// `Field` per key (its YAML key, unit, the rule its value keeps, a one-line doc) in the order
/// of the file's keys, and a `Section` per map of the file that is not a struct of its own.
/// Archives (sim/config/schema_archive.hpp) list the keys of each map, read the numbers, give
/// the lists' defaults to `--set`, and write docs/scenario.md's key table, so that a key is
/// written nowhere else. No YAML here.

#include <concepts>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

namespace twistbench::schema {

/// The rule a number (or each number of a list) keeps: kIn the closed range [lo, hi],
/// kInOpenHigh the range [lo, hi).
enum class Rule { kAny, kPositive, kNonNegative, kIn, kInOpenHigh };

/// The backends that take a key, by what they are (BackendTraits, sim/scenario/backend_types.hpp):
/// every backend, those the runner steps a model of (`simulated`), those whose model has bodies
/// and contacts (`engine`), or one backend by its name. A kind, not a word list: a key declared
/// for the engines is taken by the engine added next.
struct Backends {
  enum class Kind { kEvery, kSimulated, kEngine, kNamed };
  Kind kind = Kind::kEvery;
  std::string_view name = "";  ///< kNamed: the backend's name (its folder's)

  static constexpr Backends Every() { return {}; }
  static constexpr Backends Simulated() { return {Kind::kSimulated, ""}; }
  static constexpr Backends Engines() { return {Kind::kEngine, ""}; }
  static constexpr Backends Named(std::string_view backend) { return {Kind::kNamed, backend}; }
  constexpr bool every() const { return kind == Kind::kEvery; }
  friend constexpr bool operator==(const Backends&, const Backends&) = default;
};

/// What a key is: everything but its value.
struct Meta {
  std::string_view key;        ///< as written in YAML
  std::string_view unit = "";  ///< SI unit (or deg), "" for a pure number
  Rule rule = Rule::kAny;
  double lo = 0.0, hi = 0.0;  ///< the range of Rule::kIn and kInOpenHigh, and of a whole number
  std::string_view doc = "";  ///< one line (for a map: what it is, shown on its own row)
  /// The documented type when it is not a number, a list of numbers, a whole number or a map of
  /// its keys: "path", "string", "`a` | `b`".
  std::string_view type = "";
  /// The documented default when it is not the member's value: "required with `arcos`", ...
  std::string_view fallback = "";
  bool required = false;  ///< a missing key is an error
  bool degrees = false;   ///< written in degrees (unit "deg"), held in radians (DegToRad)
  /// Read by the loader's own code (a path, a list of pairs, a value whose checks need other
  /// keys), not by the archive; the key is still known and documented from here.
  bool custom = false;
  /// A map documented as one row (`map {its keys}`) rather than a row per key.
  bool one_row = false;
  /// A map that the loader's function for it reads (its keys' checks need one another, or it
  /// has `custom` keys): the archive does not go into it. Any other map is read by the archive
  /// with the map that holds it, key by key.
  bool own_reader = false;
  /// Only with this value of the map's `type` key (a reference type); "" for every type.
  std::string_view only = "";
  /// Known, so that its message can say what replaced it, but no longer documented.
  bool retired = false;
  /// Its default means "not given" (snapshots.every_s: 0, times_s instead): a run's record
  /// does not state it.
  bool unstated = false;
  /// The backends that take the key (every one, the simulated ones, the physics engines, or one
  /// by name). The loader refuses it on the others, with one message (BackendKeysTest checks
  /// that it does).
  Backends backends{};
  /// Why the other backends refuse it, ending the refusal's message ("a real robot keeps its
  /// own time"); "" for no reason beyond the list.
  std::string_view refused_why = "";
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

/// What `Serializable` probes with: an archive that accepts any field and any section.
struct ProbeArchive {
  template <typename T>
  void Visit(const Field<T>&) {}
  template <typename Fn>
  void Section(const Meta&, Fn&&) {}
};

/// A map of the file whose keys are declared by `Serialize` (a struct of its own).
template <typename T>
concept Serializable = requires(T& t, ProbeArchive& a) {
  t.Serialize(a);
};

/// One YAML name of an enum's value.
template <typename E>
using Named = std::pair<std::string_view, E>;

/// An enum whose YAML names are declared beside it, by a constexpr function that
/// argument-dependent lookup finds: `constexpr std::array<schema::Named<E>, N> YamlNames(E)`, in
/// the order that messages ("must be one of ...") and docs list them. The archives read it by
/// name and document its names; the loader's own code reads a `custom` one with the same names.
template <typename E>
concept NamedEnum = std::is_enum_v<E> && requires {
  YamlNames(E{});
};

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

}  // namespace twistbench::schema
