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

/// Whether a file must write the key.
enum class Need { kOptional, kRequired };

/// How the file writes a number: as the struct holds it, or in degrees for a member held in
/// radians (DegToRad on reading, RadToDeg in docs and records).
enum class Written { kAsHeld, kDegrees };

/// Who reads the key's value. kArchive: the schema archive, with its rule. kOwnCode: the
/// loader's own code (a path, a list of pairs, a value whose checks need other keys); the key is
/// still known and documented from here, and a record leaves a map of this kind as written.
/// kOwnReader: a map that the loader's function for it reads (its keys' checks need one another,
/// or it has kOwnCode keys); the archive does not go into it to read, but does to state its
/// defaults in a record.
enum class ReadBy { kArchive, kOwnCode, kOwnReader };

/// How the docs show a map: a row per key, or one row (`map {its keys}`).
enum class Layout { kKeyByKey, kOneRow };

/// A key's standing. kRetired: known, so that its message can say what replaced it, but no
/// longer documented, read or recorded. kUnstated: its default means "not given"
/// (snapshots.every_s: 0, times_s instead), so a run's record does not state it.
enum class Standing { kCurrent, kRetired, kUnstated };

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
  Need need = Need::kOptional;
  Written written = Written::kAsHeld;
  ReadBy read_by = ReadBy::kArchive;
  Layout layout = Layout::kKeyByKey;
  /// Only with this value of the map's `type` key (a reference type); "" for every type.
  std::string_view only = "";
  Standing standing = Standing::kCurrent;
  /// The backends that take the key (every one, the simulated ones, the physics engines, or one
  /// by name). The loader refuses it on the others, with one message (BackendKeysTest checks
  /// that it does).
  Backends backends{};
  /// Why the other backends refuse it, ending the refusal's message ("a real robot keeps its
  /// own time"); "" for no reason beyond the list.
  std::string_view refused_why = "";

  /// The key belongs to a map whose `type` key is `map_type` ("": the map has none, or any).
  constexpr bool OfType(std::string_view map_type) const {
    return map_type.empty() || only.empty() || only == map_type;
  }
  /// The archive reads the value (not the loader's own code) in a map of type `map_type`.
  constexpr bool ReadByArchive(std::string_view map_type = "") const {
    return read_by != ReadBy::kOwnCode && standing != Standing::kRetired && OfType(map_type);
  }
  /// It has a row in the docs' key tables (a retired key has none).
  constexpr bool Documented(std::string_view map_type = "") const {
    return standing != Standing::kRetired && OfType(map_type);
  }
  /// A run's record writes its default when the file leaves it out.
  constexpr bool Stated() const { return standing == Standing::kCurrent; }
  constexpr bool required() const { return need == Need::kRequired; }
  constexpr bool degrees() const { return written == Written::kDegrees; }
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
/// name and document its names; the loader's own code reads a `ReadBy::kOwnCode` one with the same
/// names.
template <typename E>
concept NamedEnum = std::is_enum_v<E> && requires {
  YamlNames(E{});
};

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

}  // namespace twistbench::schema
