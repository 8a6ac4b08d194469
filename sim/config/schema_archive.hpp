#pragma once
/// The archives that a struct's `Serialize` (controller/schema_field.hpp)
/// is visited with. `MapKeys` lists the keys of one map of the file, `ReadArchive` reads the
/// numbers, named enums and maps of one map with the loader's messages (yaml_reader.hpp),
/// `BackendRefusals` refuses the keys the run's backend does not take, `ExplicitDefaults`
/// states the defaults in the run's record, `ListDefaultsArchive`
/// gives `--set` the defaults of the fixed-size lists, and `MarkdownArchive` writes the rows of
/// docs/scenario.md's key table. The maps' own structure (which map holds which) comes from the
/// visit: a field of a `Serializable` type, an optional one, or a `Section` is a map.

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "controller/schema_field.hpp"
#include "controller/types.hpp"
#include "sim/config/yaml_reader.hpp"
#include "sim/io/escape.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench::yaml_read {

/// Walks a schema keeping the key path of the map it is in; `Derived` sees each key with
/// `Key(meta, field)` and the walk descends into the maps.
template <typename Derived>
class SchemaWalk {
 public:
  template <typename T>
  void Visit(const schema::Field<T>& field) {
    self().Key(field.meta, field);
    if constexpr (schema::Serializable<T>) {
      Descend(field.meta, [&] { field.value->Serialize(self()); });
    } else if constexpr (schema::IsOptional<T>::value) {
      if constexpr (schema::Serializable<typename T::value_type>) {
        typename T::value_type probe{};
        Descend(field.meta, [&] { probe.Serialize(self()); });
      }
    }
  }
  template <typename Fn>
  void Section(const schema::Meta& meta, Fn&& fn) {
    self().Key(meta, schema::Field<std::monostate*>{meta, nullptr});
    Descend(meta, [&] { fn(self()); });
  }

 protected:
  const std::string& path() const { return path_; }
  std::string PathOf(std::string_view key) const { return JoinPath(path_, key); }
  /// the maps one level down are walked only when true (a derived archive may stop early)
  bool Enter(const schema::Meta&) { return true; }

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
  template <typename Fn>
  void Descend(const schema::Meta& meta, Fn&& fn) {
    if (!self().Enter(meta)) return;
    std::string outer = path_;
    path_ = PathOf(meta.key);
    fn();
    path_ = std::move(outer);
  }
  std::string path_;
};

/// The keys of the map at `at` ("" the top level, else "robot", "controller.odometry", ...), in
/// declaration order, each with its meta.
class MapKeys : public SchemaWalk<MapKeys> {
 public:
  explicit MapKeys(std::string at) : at_(std::move(at)) {}
  template <typename T>
  void Key(const schema::Meta& meta, const T&) {
    if (path() == at_) metas.push_back(meta);
  }
  bool Enter(const schema::Meta& meta) {
    const std::string inner = PathOf(meta.key);
    return at_.compare(0, inner.size(), inner) == 0 &&
           (at_.size() == inner.size() || at_[inner.size()] == '.');
  }
  std::vector<schema::Meta> metas;

 private:
  std::string at_;
};

/// The keys the map at `at` of schema `S` declares, in order; with `only`, just those that belong
/// to that type alone (a reference type's).
template <typename S>
std::vector<std::string_view> DeclaredKeys(const std::string& at,
                                           std::optional<std::string_view> only) {
  S probe{};
  MapKeys walk(at);
  probe.Serialize(walk);
  std::vector<std::string_view> keys;
  for (const schema::Meta& m : walk.metas) {
    if (!only || m.only == *only) keys.push_back(m.key);
  }
  return keys;
}

/// The keys the map at `at` of schema `S` knows, in order.
template <typename S>
std::vector<std::string_view> KnownKeys(const std::string& at = "") {
  return DeclaredKeys<S>(at, std::nullopt);
}

/// The keys of the map at `at` that belong to the type `only` alone.
template <typename S>
std::vector<std::string_view> KeysOfType(const std::string& at, std::string_view only) {
  return DeclaredKeys<S>(at, only);
}

/// a whole number in [lo, hi]
inline std::optional<int> AsWholeNumber(ErrorList& errors, const TreeNode& node,
                                        const std::string& path, int lo, int hi) {
  const auto value = AsNumber(errors, node, path);
  if (!value) return std::nullopt;
  if (*value != std::floor(*value) || *value < lo || *value > hi) {
    errors.Add(node.source, path,
               fmt::format("must be a whole number in [{}, {}] (got {})", lo, hi, Describe(node)));
    return std::nullopt;
  }
  return static_cast<int>(*value);
}

/// Reads the numbers declared for one map that are present in it, keeping their rules; an
/// absent key keeps the member's default (a required one is reported missing), the named enums
/// (schema::NamedEnum) by their names, and the maps it holds, key by key. Strings, paths,
/// `ReadBy::kOwnCode` keys and `kOwnReader` maps are the loader's to read; so is a key of another
/// type than `only` (when `only` is given).
class ReadArchive {
 public:
  explicit ReadArchive(const MapReader& map, std::string_view only = std::string_view{})
      : map_(map), only_(only) {}

  void Visit(const schema::Field<double>& field) {
    const schema::Meta& m = field.meta;
    if (Skip(m)) return;
    const bool ranged = m.rule == schema::Rule::kIn || m.rule == schema::Rule::kInOpenHigh;
    const bool open_hi = m.rule == schema::Rule::kInOpenHigh;
    if (m.required() && ranged) {
      const TreeNode* node = map_.Require(m.key);
      if (node == nullptr) return;
      if (const auto v = AsNumberIn(map_.errors(), *node, map_.Path(m.key), m.lo, m.hi, open_hi)) {
        *field.value = Held(m, *v);
      }
    } else if (m.required()) {
      if (const auto v = RequireNumber(map_, m.key, BoundOf(m.rule))) *field.value = Held(m, *v);
    } else if (ranged) {
      double v = *field.value;
      if (map_.Get(m.key) != nullptr && ReadNumberIn(map_, m.key, v, m.lo, m.hi, open_hi)) {
        *field.value = Held(m, v);
      }
    } else {
      double v = *field.value;
      if (map_.Get(m.key) != nullptr && ReadNumber(map_, m.key, v, BoundOf(m.rule))) {
        *field.value = Held(m, v);
      }
    }
  }
  template <std::size_t N>
  void Visit(const schema::Field<std::array<double, N>>& field) {
    if (Skip(field.meta)) return;
    ReadNumbers(map_, field.meta.key, *field.value, BoundOf(field.meta.rule));
  }
  /// a list of N numbers held as an Eigen vector (a point, a force)
  template <int N>
  void Visit(const schema::Field<Eigen::Matrix<double, N, 1>>& field) {
    if (Skip(field.meta)) return;
    ReadVector(map_, field.meta.key, field.meta.required(), *field.value, BoundOf(field.meta.rule));
  }
  void Visit(const schema::Field<int>& field) {
    const schema::Meta& m = field.meta;
    if (Skip(m)) return;
    const TreeNode* node = m.required() ? map_.Require(m.key) : map_.Get(m.key);
    if (node == nullptr) return;
    if (const auto v = AsWholeNumber(map_.errors(), *node, map_.Path(m.key), static_cast<int>(m.lo),
                                     static_cast<int>(m.hi))) {
      *field.value = *v;
    }
  }
  template <schema::NamedEnum E>
  void Visit(const schema::Field<E>& field) {
    const schema::Meta& m = field.meta;
    if (Skip(m)) return;
    const TreeNode* node = m.required() ? map_.Require(m.key) : map_.Get(m.key);
    if (node == nullptr) return;
    if (const auto v = AsOneOf<E>(map_.errors(), *node, map_.Path(m.key), YamlNames(E{}))) {
      *field.value = *v;
    }
  }
  /// a map: read here, into the member, unless the loader reads it (`ReadBy::kOwnReader`,
  /// `kOwnCode`)
  template <typename T>
  void Visit(const schema::Field<T>& field) {
    if constexpr (schema::Serializable<T>) {
      if (const auto inner = Inner<T>(field.meta)) {
        ReadArchive archive(*inner);
        field.value->Serialize(archive);
      }
    } else if constexpr (schema::IsOptional<T>::value) {
      if constexpr (schema::Serializable<typename T::value_type>) {
        if (const auto inner = Inner<typename T::value_type>(field.meta)) {
          ReadArchive archive(*inner);
          field.value->emplace().Serialize(archive);
        }
      }
    }
  }
  /// a Section is a map the loader reads (controller, controller.odometry, snapshots.camera)
  template <typename Fn>
  void Section(const schema::Meta&, Fn&&) {}

 private:
  // the reader of the map `m` of schema S when the file has it and it is the archive's to read
  template <typename S>
  std::optional<MapReader> Inner(const schema::Meta& m) const {
    if (Skip(m) || m.read_by == schema::ReadBy::kOwnReader) return std::nullopt;
    const TreeNode* node = m.required() ? map_.Require(m.key) : map_.Get(m.key);
    if (node == nullptr) return std::nullopt;
    std::optional<MapReader> inner;
    inner.emplace(map_.errors(), *node, map_.Path(m.key), KnownKeys<S>());
    if (!inner->ok()) return std::nullopt;
    return inner;
  }
  bool Skip(const schema::Meta& m) const { return !m.ReadByArchive(only_); }
  static double Held(const schema::Meta& m, double written) {
    return m.degrees() ? DegToRad(written) : written;
  }
  static Bound BoundOf(schema::Rule rule) {
    switch (rule) {
      case schema::Rule::kPositive:
        return Bound::kPositive;
      case schema::Rule::kNonNegative:
        return Bound::kNonNegative;
      default:
        return Bound::kAny;
    }
  }
  const MapReader& map_;
  std::string_view only_;
};

/// Reads the numbers `out` declares from `map`, which the caller made (with its known keys).
template <typename S>
void ReadNumbersOf(const MapReader& map, S& out, std::string_view only = std::string_view{}) {
  if (!map.ok()) return;
  ReadArchive archive(map, only);
  out.Serialize(archive);
}

/// A column vector of a fixed number of doubles (Eigen::Vector3d, ...).
template <typename T>
concept EigenVector = requires {
  T::RowsAtCompileTime;
  T::ColsAtCompileTime;
  typename T::Scalar;
}
&&T::ColsAtCompileTime == 1 && T::RowsAtCompileTime > 0 &&
    std::is_same_v<typename T::Scalar, double>;

template <typename T>
concept FixedArray = requires {
  std::tuple_size<T>::value;
}
&&requires(T t) { t[0]; };

/// The defaults of the schema's fixed-size lists by key path (controller.k, snapshots.size_px),
/// for overrides such as `controller.k[1]=0.2` of a list the file does not have.
class ListDefaultsArchive : public SchemaWalk<ListDefaultsArchive> {
 public:
  template <typename T>
  void Key(const schema::Meta& meta, const schema::Field<T>& field) {
    if constexpr (FixedArray<T>) {
      std::vector<std::string> texts;
      for (const auto value : *field.value) texts.push_back(fmt::format("{}", value));
      defaults.emplace(PathOf(meta.key), std::move(texts));
    }
  }
  ListDefaults defaults;
};

/// The rows of docs/scenario.md's key table: `| key.path | type, unit | default | rule |`.
class MarkdownArchive : public SchemaWalk<MarkdownArchive> {
 public:
  /// without the default column: a file whose every key is required (the model file); with
  /// `only`, the rows of that type alone (a key of another type, `only`, left out)
  explicit MarkdownArchive(bool with_default, std::string_view only = std::string_view{})
      : with_default_(with_default), only_(only) {}
  template <typename T>
  void Key(const schema::Meta& m, const schema::Field<T>& field) {
    if (!m.Documented(only_)) return;
    constexpr bool is_map = schema::Serializable<T> || schema::IsOptional<T>::value ||
                            std::is_same_v<T, std::monostate*>;
    if (is_map && m.layout != schema::Layout::kOneRow) {
      // a map documented key by key: its own row only when it says what it is
      if (!m.doc.empty()) Row(m, m.type.empty() ? "map" : m.type, "", m.doc);
      return;
    }
    std::string type(m.type), fallback(m.fallback), rule = RuleText(m, false);
    if constexpr (std::is_same_v<T, double>) {
      if (type.empty()) type = m.unit.empty() ? "number" : fmt::format("number, {}", m.unit);
      if (fallback.empty()) fallback = Number(m, *field.value);
    } else if constexpr (std::is_same_v<T, int>) {
      if (type.empty()) type = "whole number";
      if (fallback.empty()) fallback = fmt::format("{}", *field.value);
      // a range the archive keeps; one the loader's own code checks is in the doc
      if (m.hi > m.lo) rule = fmt::format("{:g} .. {:g}", m.lo, m.hi);
    } else if constexpr (FixedArray<T>) {
      constexpr std::size_t n = std::tuple_size_v<T>;
      if (type.empty()) {
        const bool whole = std::is_integral_v<std::remove_cvref_t<decltype((*field.value)[0])>>;
        type = fmt::format("{} {}numbers", n, whole ? "whole " : "");
        if (!m.unit.empty()) type += ", " + std::string(m.unit);
      }
      if (fallback.empty()) {
        std::vector<std::string> texts;
        for (const auto v : *field.value)
          texts.push_back(fmt::format("{:.6g}", static_cast<double>(v)));
        fallback = fmt::format("[{}]", fmt::join(texts, ", "));
      }
      rule = RuleText(m, true);
    } else if constexpr (EigenVector<T>) {
      if (type.empty()) {
        type = fmt::format("{} numbers", T::RowsAtCompileTime);
        if (!m.unit.empty()) type += ", " + std::string(m.unit);
      }
      if (fallback.empty()) {
        std::vector<std::string> texts;
        for (int i = 0; i < T::RowsAtCompileTime; ++i)
          texts.push_back(fmt::format("{:.6g}", (*field.value)[i]));
        fallback = fmt::format("[{}]", fmt::join(texts, ", "));
      }
      rule = RuleText(m, true);
    } else if constexpr (std::is_integral_v<T>) {
      if (fallback.empty()) fallback = fmt::format("{}", *field.value);
    } else if constexpr (schema::NamedEnum<T>) {
      // its names; the default's, unless the declaration says what the default is
      std::vector<std::string> names;
      for (const auto& [name, value] : YamlNames(T{})) {
        names.push_back(fmt::format("`{}`", name));
        if (fallback.empty() && value == *field.value) fallback = names.back();
      }
      if (type.empty()) type = fmt::format("{}", fmt::join(names, " | "));
    }
    if constexpr (schema::Serializable<T>) {
      // `map {k1, k2, ...}` of a map documented in one row (or in place of {keys} in its type)
      MapKeys keys("");
      field.value->Serialize(keys);
      std::vector<std::string_view> names;
      for (const schema::Meta& k : keys.metas) names.push_back(k.key);
      if (type.empty()) {
        type = fmt::format("map `{{{}}}`", fmt::join(names, ", "));
      } else if (const std::size_t at = type.find("{keys}"); at != std::string::npos) {
        type.replace(at, 6, fmt::format("{{{}}}", fmt::join(names, ", ")));
      }
    }
    if (m.required()) fallback = "required";
    std::string text = rule;
    if (!m.doc.empty()) text = text.empty() ? std::string(m.doc) : text + "; " + std::string(m.doc);
    if (!m.only.empty() && only_.empty())
      text = fmt::format("`{}` only{}{}", m.only, text.empty() ? "" : ": ", text);
    Row(m, type, fallback, text);
  }
  /// a map documented in one row is not walked
  bool Enter(const schema::Meta& m) {
    return m.layout != schema::Layout::kOneRow && m.Documented();
  }
  std::string rows;

 private:
  static std::string Cell(std::string_view text) { return MarkdownCell(text); }
  void Row(const schema::Meta& m, std::string_view type, std::string_view fallback,
           std::string_view rule) {
    if (with_default_) {
      rows += fmt::format("| `{}` | {} | {} | {} |\n", PathOf(m.key), Cell(type), Cell(fallback),
                          Cell(rule));
    } else {
      rows += fmt::format("| `{}` | {} | {} |\n", PathOf(m.key), Cell(type), Cell(rule));
    }
  }
  static std::string Number(const schema::Meta& m, double held) {
    if (std::isinf(held)) return "none";
    return fmt::format("{:.6g}", m.degrees() ? RadToDeg(held) : held);
  }
  bool with_default_;
  std::string_view only_;
  static std::string RuleText(const schema::Meta& m, bool each) {
    const std::string prefix = each ? "each " : "";
    switch (m.rule) {
      case schema::Rule::kPositive:
        return prefix + "> 0";
      case schema::Rule::kNonNegative:
        return prefix + ">= 0";
      case schema::Rule::kIn:
        return fmt::format("{}in [{:g}, {:g}]", prefix, m.lo, m.hi);
      case schema::Rule::kInOpenHigh:
        return fmt::format("{}in [{:g}, {:g})", prefix, m.lo, m.hi);
      default:
        return "";
    }
  }
};

/// The backends' refusals, one rule for every key: a key whose declared `backends` do not take
/// the run's backend is refused where the file writes it, "only with robot.backend: bullet or
/// mujoco (got a map with robot.backend: kinematic)", followed by its `refused_why`. A refused
/// map is refused once, as a whole; `refused` holds the key paths so that the loader reads none
/// of them.
class BackendRefusals : public SchemaWalk<BackendRefusals> {
 public:
  BackendRefusals(const TreeNode& top, BackendType backend, ErrorList& errors)
      : top_(top), backend_(backend), errors_(errors) {}

  template <typename T>
  void Key(const schema::Meta& m, const T&) {
    if (BackendTakes(m.backends, backend_)) return;
    const std::string path = PathOf(m.key);
    const TreeNode* node = At(path);
    if (node == nullptr) return;
    errors_.Add(node->source, path,
                fmt::format("only with robot.backend: {} (got {} with robot.backend: {}){}",
                            BackendsTaking(m.backends), Describe(*node), BackendName(backend_),
                            m.refused_why.empty() ? "" : fmt::format(": {}", m.refused_why)));
    refused.insert(path);
  }
  /// a refused map's keys are not looked at
  bool Enter(const schema::Meta& m) { return BackendTakes(m.backends, backend_); }

  std::set<std::string> refused;

 private:
  // the node at a dotted key path of the file, if it writes one
  const TreeNode* At(std::string_view path) const {
    const TreeNode* node = &top_;
    for (std::size_t at = 0; at <= path.size();) {
      std::size_t end = path.find('.', at);
      if (end == std::string_view::npos) end = path.size();
      if (node->kind != TreeNode::Kind::kMap) return nullptr;
      node = node->Find(path.substr(at, end - at));
      if (node == nullptr) return nullptr;
      at = end + 1;
    }
    return node;
  }
  const TreeNode& top_;
  BackendType backend_;
  ErrorList& errors_;
};

/// Adds to the tree of a valid scenario every declared number that the file leaves out, with
/// the value the loaded scenario holds (its default), so that the record states the numbers the
/// run used and replays the same when a default changes. Left out: keys the backend does not
/// take, keys of another reference type, unlimited (infinite) values, `Standing::kUnstated` ones,
/// and the maps and non-numbers the loader reads with its own code (enums, paths, robot.firmware,
/// whose values are the model file's, robot.arcos).
class ExplicitDefaults {
 public:
  ExplicitDefaults(TreeNode& root, BackendType backend) : map_(&root), backend_(backend) {}

  // a number the loader reads with its own code (controller.odometry.gyro_weight) is stated too
  void Visit(const schema::Field<double>& field) {
    if (!Takes(field.meta, true) || !std::isfinite(*field.value)) return;
    if (const auto text = Written(field.meta, *field.value)) Add(field.meta.key, Scalar(*text));
  }
  void Visit(const schema::Field<std::uint64_t>& field) {
    if (Takes(field.meta, true)) Add(field.meta.key, Scalar(fmt::format("{}", *field.value)));
  }
  template <std::size_t N>
  void Visit(const schema::Field<std::array<double, N>>& field) {
    if (!Takes(field.meta)) return;
    TreeNode list = Node(TreeNode::Kind::kList);
    for (const double v : *field.value) {
      if (!std::isfinite(v)) return;
      list.children.push_back(Scalar(fmt::format("{}", v)));
    }
    Add(field.meta.key, std::move(list));
  }
  template <std::size_t N>
  void Visit(const schema::Field<std::array<int, N>>& field) {
    if (!Takes(field.meta)) return;
    TreeNode list = Node(TreeNode::Kind::kList);
    for (const int v : *field.value) list.children.push_back(Scalar(fmt::format("{}", v)));
    Add(field.meta.key, std::move(list));
  }
  void Visit(const schema::Field<int>& field) {
    if (Takes(field.meta)) Add(field.meta.key, Scalar(fmt::format("{}", *field.value)));
  }
  template <typename T>
  void Visit(const schema::Field<T>& field) {
    if constexpr (schema::Serializable<T>) {
      Into(field.meta, true, [&] { field.value->Serialize(*this); });
    } else if constexpr (schema::IsOptional<T>::value) {
      if constexpr (schema::Serializable<typename T::value_type>) {
        if (field.value->has_value())
          Into(field.meta, false, [&] { (*field.value)->Serialize(*this); });
      }
    }
  }
  template <typename Fn>
  void Section(const schema::Meta& meta, Fn&& fn) {
    Into(meta, true, [&] { fn(*this); });
  }

 private:
  static TreeNode Node(TreeNode::Kind kind) {
    TreeNode node;
    node.kind = kind;
    node.source.file = "(default)";
    return node;
  }
  static TreeNode Scalar(std::string text) {
    TreeNode node = Node(TreeNode::Kind::kScalar);
    node.text = std::move(text);
    return node;
  }
  // an absent key of the current map that this run's file may have (a `ReadBy::kOwnCode` one only
  // when `any_custom`: a number the loader reads with its own code)
  bool Takes(const schema::Meta& m, bool any_custom = false) const {
    if (map_ == nullptr || (m.read_by == schema::ReadBy::kOwnCode && !any_custom) || !m.Stated() ||
        map_->Find(m.key) != nullptr) {
      return false;
    }
    return Applies(m);
  }
  // the key belongs to this run's backend and to the type of its map
  bool Applies(const schema::Meta& m) const {
    if (!BackendTakes(m.backends, backend_)) return false;
    if (!m.only.empty()) {
      const TreeNode* type = map_->Find("type");
      if (type == nullptr || type->text != m.only) return false;
    }
    return true;
  }
  void Add(std::string_view key, TreeNode value) {
    map_->keys.emplace_back(key);
    map_->key_sources.push_back(value.source);
    map_->children.push_back(std::move(value));
  }
  // the shortest text that reads back as `held` (degrees: through DegToRad)
  static std::optional<std::string> Written(const schema::Meta& m, double held) {
    if (!m.degrees()) return fmt::format("{}", held);
    const double deg = RadToDeg(held);
    for (int digits = 1; digits <= 17; ++digits) {
      const std::string text = fmt::format("{:.{}g}", deg, digits);
      double back = 0.0;
      if (ParseNumber(text, back) == NumberParse::kOk && DegToRad(back) == held) return text;
    }
    return std::nullopt;
  }
  // the map `meta.key` of the current map: the one in the file, or (`create`) a new one, kept
  // when something was added to it
  template <typename Fn>
  void Into(const schema::Meta& meta, bool create, Fn&& fn) {
    // a map the loader reads with its own code (robot.firmware: the model's values, robot.arcos:
    // a device excludes a port) is left as written
    if (map_ == nullptr || meta.read_by == schema::ReadBy::kOwnCode || !meta.Documented() ||
        !Applies(meta))
      return;
    TreeNode* outer = map_;
    TreeNode* inner = outer->Find(meta.key);
    if (inner != nullptr && inner->kind != TreeNode::Kind::kMap) return;
    if (inner == nullptr && !create) return;
    if (inner == nullptr) {
      Add(meta.key, Node(TreeNode::Kind::kMap));
      inner = &outer->children.back();
      map_ = inner;
      fn();
      map_ = outer;
      if (outer->children.back().keys.empty()) {
        outer->keys.pop_back();
        outer->key_sources.pop_back();
        outer->children.pop_back();
      }
      return;
    }
    map_ = inner;
    fn();
    map_ = outer;
  }
  TreeNode* map_;
  BackendType backend_;
};

}  // namespace twistbench::yaml_read
