#pragma once
/// A YAML document as a plain tree in which every node remembers
/// where it came from (file:line:col, 1-based), so that --set overrides can be merged into it
/// and every error can point at its source. Also the collector of ConfigErrors and the strict
/// scalar parsers the loaders share (sim/scenario/yaml_reader.hpp reads its maps and lists).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario/scenario_loader.hpp"

namespace twistbench::yaml_read {

/// Bounds on what one YAML document may be (docs/scenario.md): nesting depth, nodes after
/// alias expansion, and the size of any file read as text (scenarios, models, CSV references).
inline constexpr int kMaxYamlDepth = 64;
inline constexpr std::size_t kMaxYamlNodes = 200'000;
inline constexpr std::uintmax_t kMaxTextFileBytes = 64ull << 20;

/// Where a node (or a key) was written.
struct Source {
  std::string file;  ///< as the user named it, or "--set"
  int line = 1;      ///< 1-based
  int column = 1;    ///< 1-based
};

/// One YAML node and its source. Maps keep their keys in file order, duplicates included.
struct TreeNode {
  enum class Kind { kNull, kScalar, kMap, kList };

  Kind kind = Kind::kNull;
  Source source;
  std::string text;                 ///< kScalar: the scalar's value (quotes removed)
  bool plain = true;                ///< kScalar: unquoted and untagged (so it may be a number)
  std::vector<std::string> keys;    ///< kMap: keys, in file order
  std::vector<Source> key_sources;  ///< kMap: where each key was written
  std::vector<TreeNode> children;   ///< kMap: values, parallel to keys; kList: the items

  /// The value of the first `key` of a map, or nullptr (also when this is not a map).
  const TreeNode* Find(std::string_view key) const;
  TreeNode* Find(std::string_view key);
};

/// Collects ConfigErrors.
class ErrorList {
 public:
  /// Records "source: key_path: message".
  void Add(const Source& source, std::string key_path, std::string message);
  std::vector<ConfigError>& errors() { return errors_; }
  bool empty() const { return errors_.empty(); }

 private:
  std::vector<ConfigError> errors_;
};

/// "a.b" from "a" and "b"; just "b" when `parent` is empty.
std::string JoinPath(std::string_view parent, std::string_view key);
/// "a[3]".
std::string IndexPath(std::string_view parent, std::size_t index);

/// What a node holds, for "(got X)": the scalar as written (in quotes when it was quoted),
/// "a map", "a list" or "nothing".
std::string Describe(const TreeNode& node);

/// Text from a file as an error message quotes it: at most 40 characters, control and non-ASCII
/// bytes as \xNN, "..." where cut. A message never echoes a file (a CSV pointed at /etc/shadow,
/// a 300 MB line of zeros).
std::string Excerpt(std::string_view text);

/// Reads a whole file. On failure returns nullopt and sets `why` ("no such file", ...).
std::optional<std::string> ReadTextFile(const std::filesystem::path& path, std::string& why);

/// Parses one YAML document. A parse error (reported with yaml-cpp's mark) returns nullopt;
/// duplicate keys are reported and kept in the tree. An empty document is an empty map at 1:1.
std::optional<TreeNode> ParseYaml(std::string_view text, const std::string& file,
                                  ErrorList& errors);

/// Default values of the fixed-size lists of a schema, by key path ("controller.k"), as
/// scalar texts: an override indexing into an absent list starts from these.
using ListDefaults = std::map<std::string, std::vector<std::string>, std::less<>>;

/// Applies one --set override "key.path=value" (the `position`-th, 1-based) to `root`:
/// creates missing map keys (and absent lists named in `list_defaults`), replaces only
/// scalars (or nulls). Problems are reported against file "--set", line `position`.
void ApplyOverride(std::string_view override_text, int position, const ListDefaults& list_defaults,
                   TreeNode& root, ErrorList& errors);

/// One override "key.path=value" written in a file (a study's sweep value, overrides entry or
/// controllers item): the keys it creates remember `key_at`, the value it sets `value_at`, so
/// that whatever the loader finds wrong with it is reported where it was written.
struct PlacedOverride {
  std::string text;  ///< "key.path=value", parsed exactly as a --set override
  Source key_at;     ///< where the key path was written
  Source value_at;   ///< where the value was written
};

/// An override written in a file as a string scalar "key.path=value" (an item of a study's or a
/// suite's `overrides`): the key placed at the string's first character (after a quote), the
/// value after the '='.
PlacedOverride PlaceOverrideString(const TreeNode& item);

/// Same as ApplyOverride, with the override's own sources.
void ApplyPlacedOverride(const PlacedOverride& placed, const ListDefaults& list_defaults,
                         TreeNode& root, ErrorList& errors);

/// A key path's bounds (docs/limits.md): no scenario key is nested deeper than a few levels,
/// and a longer path would only make the tree it creates deep.
inline constexpr std::size_t kMaxKeyPathChars = 1000;
inline constexpr std::size_t kMaxKeyPathSteps = 32;

/// Why `path` exceeds a key path's bounds, or nothing.
std::optional<std::string> KeyPathBoundProblem(std::string_view path);

/// One override value as a host language holds it (the values of Python's overrides dict): a
/// single value, as --set takes (a list is set item by item, `key[0]=...`).
struct OverrideScalar {
  enum class Kind { kBool, kInteger, kReal, kText };
  Kind kind = Kind::kText;
  bool flag = false;  ///< kBool
  double real = 0.0;  ///< kReal
  std::string text;   ///< kInteger: its digits; kText: the text
};

/// "key=value" as --set takes it, or nullopt with `why`: a key path beyond its bounds, empty or
/// holding '=', a key or text TextProblem() refuses (a NUL byte, bytes that are not UTF-8).
/// Booleans become true/false, reals their shortest round-trip text.
std::optional<std::string> OverrideFromValue(std::string_view key, const OverrideScalar& value,
                                             std::string& why);

/// The key path in one spelling ("a.b[2].c"; "[02]" becomes "[2]"), or nullopt when it is not
/// a key path: map keys of any characters but '.', '[' and ']', each followed by any indexes.
std::optional<std::string> CanonicalKeyPath(std::string_view path);

/// The tree as YAML text (lists of scalars in flow style).
std::string EmitYaml(const TreeNode& root);

/// Result of parsing a number strictly.
enum class NumberParse { kOk, kNotANumber, kNotFinite };

/// Parses a YAML 1.2 decimal number (int or float, optional sign and exponent). `.inf`,
/// `.nan` and values too large for a double are kNotFinite; anything else is kNotANumber.
NumberParse ParseNumber(std::string_view text, double& value);

/// Levenshtein distance between two strings.
std::size_t EditDistance(std::string_view a, std::string_view b);

}  // namespace twistbench::yaml_read
