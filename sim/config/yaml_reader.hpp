#pragma once
/// The strict readers every twistbench file is read with: scenarios and their disturbances, and
/// the studies, compare suites and tunes of sim/study (a schema map, numbers in a range,
/// fixed-size lists, enums, whole numbers), each reporting problems to an ErrorList in the
/// `file:line:col: key.path: message (got X)` form. Public: a new file format reads its YAML
/// through these and sim/config/config_tree.hpp, so its messages are the loader's.

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "controller/control_law.hpp"
#include "sim/config/config_tree.hpp"

namespace twistbench::yaml_read {

/// The range a number must lie in.
enum class Bound { kAny, kPositive, kNonNegative };

template <typename T>
using Choices = std::initializer_list<std::pair<std::string_view, T>>;

inline std::string Items(std::size_t n) { return fmt::format("{} item{}", n, n == 1 ? "" : "s"); }

/// a map of the schema: checks its type and its keys, then hands out values
class MapReader {
 public:
  // reports a node that is not a map and every key not in `known` (nearest known key
  // suggested when within edit distance 2)
  MapReader(ErrorList& errors, const TreeNode& node, std::string path,
            const std::vector<std::string_view>& known)
      : errors_(errors), node_(node), path_(std::move(path)) {
    if (node_.kind != TreeNode::Kind::kMap) {
      errors_.Add(node_.source, path_, fmt::format("expected a map (got {})", Describe(node_)));
      return;
    }
    for (std::size_t i = 0; i < node_.keys.size(); ++i) {
      const std::string& key = node_.keys[i];
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      std::string_view nearest;
      std::size_t best = 3;
      for (const std::string_view candidate : known) {
        const std::size_t d = yaml_read::EditDistance(key, candidate);
        if (d < best) best = d, nearest = candidate;
      }
      errors_.Add(node_.key_sources[i], Path(key),
                  nearest.empty() ? std::string("unknown key")
                                  : fmt::format("unknown key (did you mean \"{}\"?)", nearest));
    }
  }

  bool ok() const { return node_.kind == TreeNode::Kind::kMap; }
  const TreeNode& node() const { return node_; }
  ErrorList& errors() const { return errors_; }
  std::string Path(std::string_view key) const { return JoinPath(path_, key); }

  // the value of `key`, or nullptr when absent
  const TreeNode* Get(std::string_view key) const { return ok() ? node_.Find(key) : nullptr; }

  // the value of `key`; reports it missing (at this map) when absent
  const TreeNode* Require(std::string_view key) const {
    if (!ok()) return nullptr;
    const TreeNode* value = node_.Find(key);
    if (value == nullptr) errors_.Add(node_.source, Path(key), "missing required key");
    return value;
  }

 private:
  ErrorList& errors_;
  const TreeNode& node_;
  std::string path_;
};

/// a finite number in `bound`
inline std::optional<double> AsNumber(ErrorList& errors, const TreeNode& node,
                                      const std::string& path, Bound bound = Bound::kAny) {
  double value = 0.0;
  const NumberParse parsed = (node.kind == TreeNode::Kind::kScalar && node.plain)
                                 ? yaml_read::ParseNumber(node.text, value)
                                 : NumberParse::kNotANumber;
  if (parsed == NumberParse::kNotANumber) {
    errors.Add(node.source, path, fmt::format("expected a number (got {})", Describe(node)));
    return std::nullopt;
  }
  if (parsed == NumberParse::kNotFinite) {
    errors.Add(node.source, path, fmt::format("must be finite (got {})", Describe(node)));
    return std::nullopt;
  }
  if (bound == Bound::kPositive && !(value > 0.0)) {
    errors.Add(node.source, path, fmt::format("must be > 0 (got {})", Describe(node)));
    return std::nullopt;
  }
  if (bound == Bound::kNonNegative && !(value >= 0.0)) {
    errors.Add(node.source, path, fmt::format("must be >= 0 (got {})", Describe(node)));
    return std::nullopt;
  }
  return value;
}

/// an optional number: `out` keeps its default when absent; false when present and invalid
inline bool ReadNumber(const MapReader& map, std::string_view key, double& out,
                       Bound bound = Bound::kAny) {
  const TreeNode* node = map.Get(key);
  if (node == nullptr) return true;
  const auto value = AsNumber(map.errors(), *node, map.Path(key), bound);
  if (value) out = *value;
  return value.has_value();
}

/// a number in [lo, hi], or in [lo, hi) when `open_hi` (a bound that keeps the work finite:
/// docs/limits.md)
inline std::optional<double> AsNumberIn(ErrorList& errors, const TreeNode& node,
                                        const std::string& path, double lo, double hi,
                                        bool open_hi = false) {
  const auto value = AsNumber(errors, node, path, Bound::kAny);
  if (!value) return std::nullopt;
  if (!(*value >= lo && (open_hi ? *value < hi : *value <= hi))) {
    errors.Add(
        node.source, path,
        fmt::format("must be in [{}, {}{} (got {})", lo, hi, open_hi ? ")" : "]", Describe(node)));
    return std::nullopt;
  }
  return value;
}

/// an optional number in [lo, hi] (or [lo, hi) when `open_hi`); false when present and invalid
inline bool ReadNumberIn(const MapReader& map, std::string_view key, double& out, double lo,
                         double hi, bool open_hi = false) {
  const TreeNode* node = map.Get(key);
  if (node == nullptr) return true;
  const auto value = AsNumberIn(map.errors(), *node, map.Path(key), lo, hi, open_hi);
  if (value) out = *value;
  return value.has_value();
}

/// a required number
inline std::optional<double> RequireNumber(const MapReader& map, std::string_view key,
                                           Bound bound) {
  const TreeNode* node = map.Require(key);
  if (node == nullptr) return std::nullopt;
  return AsNumber(map.errors(), *node, map.Path(key), bound);
}

/// a list of exactly n numbers, each in `bound`
inline std::optional<std::vector<double>> AsNumberList(ErrorList& errors, const TreeNode& node,
                                                       const std::string& path, std::size_t n,
                                                       Bound bound) {
  if (node.kind != TreeNode::Kind::kList) {
    errors.Add(node.source, path,
               fmt::format("expected a list of {} numbers (got {})", n, Describe(node)));
    return std::nullopt;
  }
  if (node.children.size() != n) {
    errors.Add(
        node.source, path,
        fmt::format("expected a list of {} numbers (got {})", n, Items(node.children.size())));
    return std::nullopt;
  }
  std::vector<double> values;
  for (std::size_t i = 0; i < n; ++i) {
    const auto value = AsNumber(errors, node.children[i], IndexPath(path, i), bound);
    if (value) values.push_back(*value);
  }
  if (values.size() != n) return std::nullopt;
  return values;
}

/// an optional fixed-size list of numbers; false when present and invalid
template <std::size_t N>
bool ReadNumbers(const MapReader& map, std::string_view key, std::array<double, N>& out,
                 Bound bound) {
  const TreeNode* node = map.Get(key);
  if (node == nullptr) return true;
  const auto values = AsNumberList(map.errors(), *node, map.Path(key), N, bound);
  if (!values) return false;
  std::copy(values->begin(), values->end(), out.begin());
  return true;
}

/// an optional list of N numbers into `out` (Eigen); reported missing when `required` and
/// absent; false when present and invalid
template <int N>
bool ReadVector(const MapReader& map, std::string_view key, bool required,
                Eigen::Matrix<double, N, 1>& out, Bound bound = Bound::kAny) {
  const TreeNode* node = required ? map.Require(key) : map.Get(key);
  if (node == nullptr) return !required;
  const auto values =
      AsNumberList(map.errors(), *node, map.Path(key), static_cast<std::size_t>(N), bound);
  if (!values) return false;
  for (int i = 0; i < N; ++i) out[i] = (*values)[static_cast<std::size_t>(i)];
  return true;
}

/// any scalar, as text
inline std::optional<std::string> AsString(ErrorList& errors, const TreeNode& node,
                                           const std::string& path) {
  if (node.kind != TreeNode::Kind::kScalar) {
    errors.Add(node.source, path, fmt::format("expected a string (got {})", Describe(node)));
    return std::nullopt;
  }
  return node.text;
}

/// a non-empty list, each item handed to `item(node, path)`
template <typename F>
void ForEachItem(ErrorList& errors, const TreeNode& node, const std::string& path, F item) {
  if (node.kind != TreeNode::Kind::kList || node.children.empty()) {
    errors.Add(node.source, path,
               fmt::format("expected a non-empty list (got {})", Describe(node)));
    return;
  }
  for (std::size_t i = 0; i < node.children.size(); ++i) item(node.children[i], IndexPath(path, i));
}

/// one of `choices` (any range of {name, value} pairs), by name
template <typename T, typename Range>
std::optional<T> AsOneOf(ErrorList& errors, const TreeNode& node, const std::string& path,
                         const Range& choices) {
  if (node.kind == TreeNode::Kind::kScalar) {
    for (const auto& [name, value] : choices) {
      if (node.text == name) return value;
    }
  }
  std::string names;
  for (const auto& choice : choices) {
    names += names.empty() ? "" : ", ";
    names += choice.first;
  }
  errors.Add(node.source, path, fmt::format("must be one of {} (got {})", names, Describe(node)));
  return std::nullopt;
}

/// one of `choices`, by name
template <typename T>
std::optional<T> AsEnum(ErrorList& errors, const TreeNode& node, const std::string& path,
                        Choices<T> choices) {
  return AsOneOf<T>(errors, node, path, choices);
}

/// the name of a registered control law (controller/control_law.hpp), or `python`, `plugin`
inline std::optional<std::string> AsControlLaw(ErrorList& errors, const TreeNode& node,
                                               const std::string& path) {
  std::vector<std::pair<std::string_view, std::string>> names;
  for (const ControlLawInfo& law : ControlLaws()) names.emplace_back(law.name, law.name);
  names.emplace_back(kPythonLawType, kPythonLawType);  // controller.python's class
  names.emplace_back(kPluginLawType, kPluginLawType);  // controller.plugin's library
  return AsOneOf<std::string>(errors, node, path, names);
}

/// a uint64 written in decimal
inline std::optional<std::uint64_t> AsSeed(ErrorList& errors, const TreeNode& node,
                                           const std::string& path) {
  const std::string_view text = node.text;
  const bool digits =
      node.kind == TreeNode::Kind::kScalar && node.plain && !text.empty() &&
      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (!digits) {
    errors.Add(node.source, path,
               fmt::format("expected a whole number >= 0 (got {})", Describe(node)));
    return std::nullopt;
  }
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    errors.Add(node.source, path, fmt::format("must be below 2^64 (got {})", Describe(node)));
    return std::nullopt;
  }
  return value;
}

}  // namespace twistbench::yaml_read
