#pragma once
/// YAML text to the config tree (sim/config/config_tree.hpp) and back, with yaml-cpp, the only
/// file that sees it; and the --set overrides merged into a tree.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/config/config_tree.hpp"

namespace twistbench::yaml_read {

/// Parses one YAML document. A parse error (reported with yaml-cpp's mark) returns nullopt;
/// duplicate keys are reported and kept in the tree. An empty document is an empty map at 1:1.
std::optional<TreeNode> ParseYaml(std::string_view text, const std::string& file,
                                  ErrorList& errors);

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

}  // namespace twistbench::yaml_read
