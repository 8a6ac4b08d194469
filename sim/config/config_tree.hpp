#pragma once
/// A config file (YAML) as a plain tree in which every node remembers where it came from
/// (file:line:col, 1-based), so that --set overrides can be merged into it and every error can
/// point at its source; the collector of ConfigErrors; and the strict scalar parsers every
/// reader shares (sim/config/yaml_reader.hpp reads its maps and lists). No YAML library here:
/// the loader parses text into this tree (sim/loader/yaml_tree.hpp).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace twistbench {

/// One problem found in an input file (scenario, model, CSV) or in a --set override.
struct ConfigError {
  std::string file;      ///< file as the user named it, or "--set" for a command-line override
  int line = 0;          ///< 1-based
  int column = 0;        ///< 1-based
  std::string key_path;  ///< e.g. "controller.k[2]"
  std::string message;   ///< what is wrong, ending in "(got X)" where a value was seen
  /// "file:line:col: key.path: message"
  std::string Format() const;
};

}  // namespace twistbench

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

/// Default values of the fixed-size lists of a schema, by key path ("controller.k"), as
/// scalar texts: an override indexing into an absent list starts from these.
using ListDefaults = std::map<std::string, std::vector<std::string>, std::less<>>;

/// Result of parsing a number strictly.
enum class NumberParse { kOk, kNotANumber, kNotFinite };

/// Parses a YAML 1.2 decimal number (int or float, optional sign and exponent). `.inf`,
/// `.nan` and values too large for a double are kNotFinite; anything else is kNotANumber.
NumberParse ParseNumber(std::string_view text, double& value);

/// Levenshtein distance between two strings.
std::size_t EditDistance(std::string_view a, std::string_view b);

}  // namespace twistbench::yaml_read
