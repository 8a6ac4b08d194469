#include "sim/loader/yaml_tree.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "sim/io/escape.hpp"
#include "sim/io/read_file.hpp"

namespace twistbench::yaml_read {
namespace {

constexpr std::string_view kSetFile = "--set";

// a 0-based yaml-cpp mark as a 1-based source; null marks fall back
Source FromMark(const YAML::Mark& mark, const std::string& file, const Source& fallback) {
  if (mark.is_null() || mark.line < 0 || mark.column < 0) return fallback;
  return Source{file, mark.line + 1, mark.column + 1};
}

// what one document may expand to: aliases share nodes in yaml-cpp, so a recursive alias
// (`a: &a [*a]`) is a cycle and nested aliases (a "billion laughs") multiply; both are cut off
// here, before they exhaust the stack or the memory
struct Budget {
  int depth = 0;          // levels below the root now
  std::size_t nodes = 0;  // nodes made so far
  bool exceeded = false;  // reported once
};

TreeNode Convert(const YAML::Node& node, const std::string& file, const Source& fallback,
                 const std::string& path, ErrorList& errors, Budget& budget) {
  TreeNode out;
  out.source = FromMark(node.Mark(), file, fallback);
  if (budget.exceeded) return out;
  if (++budget.nodes > kMaxYamlNodes || budget.depth >= kMaxYamlDepth) {
    budget.exceeded = true;
    // the path of a cycle grows without end: its first steps say where
    errors.Add(
        out.source, path.size() > 40 ? fmt::format("{}...", path.substr(0, 40)) : path,
        budget.nodes > kMaxYamlNodes
            ? fmt::format("the document expands to more than {} nodes (aliases that "
                          "repeat aliases?)",
                          kMaxYamlNodes)
            : fmt::format("nested deeper than {} levels (a recursive alias?)", kMaxYamlDepth));
    return out;
  }
  ++budget.depth;
  struct Leave {
    Budget& b;
    ~Leave() { --b.depth; }
  } leave{budget};
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      out.kind = TreeNode::Kind::kScalar;
      out.text = node.Scalar();
      out.plain = node.Tag() == "?";
      // every text may end up in a JSON, CSV or HTML output: it must be one
      if (const auto problem = TextProblem(out.text)) {
        errors.Add(out.source, path, fmt::format("the value {}", *problem));
      }
      break;
    case YAML::NodeType::Sequence: {
      out.kind = TreeNode::Kind::kList;
      std::size_t i = 0;
      for (const YAML::Node& item : node) {
        out.children.push_back(Convert(item, file, out.source, IndexPath(path, i), errors, budget));
        ++i;
      }
      break;
    }
    case YAML::NodeType::Map:
      out.kind = TreeNode::Kind::kMap;
      for (auto it = node.begin(); it != node.end(); ++it) {
        const Source key_source = FromMark(it->first.Mark(), file, out.source);
        // keys must be plain strings
        if (!it->first.IsScalar()) {
          TreeNode key = Convert(it->first, file, key_source, path, errors, budget);
          errors.Add(key_source, path,
                     fmt::format("expected a string key (got {})", Describe(key)));
          continue;
        }
        const std::string key = it->first.Scalar();
        if (const auto problem = TextProblem(key)) {
          errors.Add(key_source, path, fmt::format("a key {}", *problem));
          continue;
        }
        const std::string key_path = JoinPath(path, key);
        // duplicates are reported; the first one stays in effect
        if (const auto first = std::find(out.keys.begin(), out.keys.end(), key);
            first != out.keys.end()) {
          const auto index = static_cast<std::size_t>(first - out.keys.begin());
          errors.Add(key_source, key_path,
                     fmt::format("duplicate key (first at line {})", out.key_sources[index].line));
        }
        out.keys.push_back(key);
        out.key_sources.push_back(key_source);
        // an empty value points at its key, not at the next token
        TreeNode value = Convert(it->second, file, key_source, key_path, errors, budget);
        if (value.kind == TreeNode::Kind::kNull) value.source = key_source;
        out.children.push_back(std::move(value));
      }
      break;
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      out.kind = TreeNode::Kind::kNull;
      break;
  }
  return out;
}

// one step of an override's key path: a map key, then any list indexes
struct PathStep {
  std::string key;
  std::vector<std::size_t> indexes;
};

std::optional<std::vector<PathStep>> ParseKeyPath(std::string_view path) {
  if (KeyPathBoundProblem(path)) return std::nullopt;
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (true) {
    PathStep step;
    while (i < path.size() && path[i] != '.' && path[i] != '[' && path[i] != ']') {
      step.key.push_back(path[i++]);
    }
    if (step.key.empty()) return std::nullopt;
    // [n][m]...
    while (i < path.size() && path[i] == '[') {
      ++i;
      std::size_t index = 0;
      const std::size_t digits_start = i;
      while (i < path.size() && path[i] >= '0' && path[i] <= '9') {
        if (i - digits_start >= 9) return std::nullopt;
        index = index * 10 + static_cast<std::size_t>(path[i++] - '0');
      }
      if (i == digits_start || i >= path.size() || path[i] != ']') return std::nullopt;
      ++i;
      step.indexes.push_back(index);
    }
    steps.push_back(std::move(step));
    if (i == path.size()) return steps;
    if (path[i] != '.') return std::nullopt;
    ++i;
  }
}

bool AllFlat(const TreeNode& node) {
  return std::all_of(node.children.begin(), node.children.end(), [](const TreeNode& child) {
    if (child.kind == TreeNode::Kind::kMap) return false;
    return child.kind != TreeNode::Kind::kList || AllFlat(child);
  });
}

void Emit(const TreeNode& node, YAML::Emitter& out) {
  switch (node.kind) {
    case TreeNode::Kind::kNull:
      out << YAML::Null;
      break;
    case TreeNode::Kind::kScalar:
      if (node.plain) {
        out << node.text;
      } else {
        out << YAML::DoubleQuoted << node.text;
      }
      break;
    case TreeNode::Kind::kList:
      if (AllFlat(node)) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const TreeNode& child : node.children) Emit(child, out);
      out << YAML::EndSeq;
      break;
    case TreeNode::Kind::kMap:
      out << YAML::BeginMap;
      for (std::size_t i = 0; i < node.keys.size(); ++i) {
        out << YAML::Key << node.keys[i] << YAML::Value;
        Emit(node.children[i], out);
      }
      out << YAML::EndMap;
      break;
  }
}

}  // namespace

std::optional<TreeNode> ParseYaml(std::string_view text, const std::string& file,
                                  ErrorList& errors) {
  const Source start{file, 1, 1};
  YAML::Node document;
  try {
    document = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    errors.Add(FromMark(e.mark, file, start), "", fmt::format("malformed YAML: {}", e.msg));
    return std::nullopt;
  }
  Budget budget;
  TreeNode root = Convert(document, file, start, "", errors, budget);
  if (budget.exceeded) return std::nullopt;
  // an empty document is an empty map (so that the missing keys get reported)
  if (root.kind == TreeNode::Kind::kNull) {
    root.kind = TreeNode::Kind::kMap;
    root.source = start;
  }
  return root;
}

void ApplyOverride(std::string_view override_text, int position, const ListDefaults& list_defaults,
                   TreeNode& root, ErrorList& errors) {
  const Source at_path{std::string(kSetFile), position, 1};
  const std::size_t eq = override_text.find('=');
  // the value starts after the '='
  Source at_value = at_path;
  if (eq != std::string_view::npos) at_value.column = static_cast<int>(eq) + 2;
  ApplyPlacedOverride(PlacedOverride{std::string(override_text), at_path, at_value}, list_defaults,
                      root, errors);
}

std::optional<std::string> KeyPathBoundProblem(std::string_view path) {
  if (path.size() > kMaxKeyPathChars) {
    return fmt::format("a key path has at most {} characters (got {})", kMaxKeyPathChars,
                       path.size());
  }
  const auto steps = static_cast<std::size_t>(std::count(path.begin(), path.end(), '.') +
                                              std::count(path.begin(), path.end(), '[') + 1);
  if (steps > kMaxKeyPathSteps) {
    return fmt::format("a key path has at most {} keys and indexes (got {})", kMaxKeyPathSteps,
                       steps);
  }
  return std::nullopt;
}

std::optional<std::string> OverrideFromValue(std::string_view key, const OverrideScalar& value,
                                             std::string& why) {
  if (const auto problem = KeyPathBoundProblem(key)) {
    why = *problem;
    return std::nullopt;
  }
  if (const auto problem = TextProblem(key)) {
    why = fmt::format("the key {}", *problem);
    return std::nullopt;
  }
  if (key.find('=') != std::string_view::npos || !ParseKeyPath(key)) {
    why = fmt::format(
        "expected a key path: keys joined by '.', each followed by any [index], without '=' "
        "(got \"{}\")",
        Excerpt(key));
    return std::nullopt;
  }
  std::string text;
  switch (value.kind) {
    case OverrideScalar::Kind::kBool:
      text = value.flag ? "true" : "false";
      break;
    case OverrideScalar::Kind::kReal:
      // as Python's repr writes it: a whole number keeps its ".0"
      text = fmt::format("{}", value.real);
      if (text.find_first_of(".ein") == std::string::npos) text += ".0";
      break;
    case OverrideScalar::Kind::kInteger:
    case OverrideScalar::Kind::kText:
      if (const auto problem = TextProblem(value.text)) {
        why = fmt::format("{}: the value {}", Excerpt(key), *problem);
        return std::nullopt;
      }
      text = value.text;
      break;
  }
  return fmt::format("{}={}", key, text);
}

std::optional<std::string> CanonicalKeyPath(std::string_view path) {
  const auto steps = ParseKeyPath(path);
  if (!steps) return std::nullopt;
  std::string out;
  for (const PathStep& step : *steps) {
    out = JoinPath(out, step.key);
    for (const std::size_t index : step.indexes) out = IndexPath(out, index);
  }
  return out;
}

PlacedOverride PlaceOverrideString(const TreeNode& item) {
  PlacedOverride placed{item.text, item.source, item.source};
  // a quoted string starts one column after its quote
  if (!item.plain) ++placed.key_at.column;
  placed.value_at = placed.key_at;
  if (const std::size_t eq = item.text.find('='); eq != std::string::npos) {
    placed.value_at.column += static_cast<int>(eq) + 1;
  }
  return placed;
}

void ApplyPlacedOverride(const PlacedOverride& placed, const ListDefaults& list_defaults,
                         TreeNode& root, ErrorList& errors) {
  const std::string_view override_text = placed.text;
  const Source& at_path = placed.key_at;
  const Source& at_value = placed.value_at;
  const std::size_t eq = override_text.find('=');
  if (eq == std::string_view::npos) {
    errors.Add(at_path, "",
               fmt::format("malformed override, expected key.path=value (got {})", override_text));
    return;
  }
  const std::string_view path_text = override_text.substr(0, eq);
  const std::string_view value_text = override_text.substr(eq + 1);
  if (const auto problem = KeyPathBoundProblem(path_text)) {
    errors.Add(at_path, "", *problem);
    return;
  }
  if (const auto problem = TextProblem(path_text)) {
    errors.Add(at_path, "", fmt::format("the key path {}", *problem));
    return;
  }
  const auto steps = ParseKeyPath(path_text);
  if (!steps) {
    errors.Add(at_path, "", fmt::format("malformed key path (got {})", path_text));
    return;
  }

  // the value: one YAML scalar (or nothing)
  TreeNode value;
  value.source = at_value;
  try {
    const YAML::Node parsed = YAML::Load(std::string(value_text));
    if (parsed.IsMap() || parsed.IsSequence()) {
      errors.Add(
          at_value, std::string(path_text),
          fmt::format("expected a single value (got {})", parsed.IsMap() ? "a map" : "a list"));
      return;
    }
    if (parsed.IsScalar()) {
      if (const auto problem = TextProblem(parsed.Scalar())) {
        errors.Add(at_value, std::string(path_text), fmt::format("the value {}", *problem));
        return;
      }
      value.kind = TreeNode::Kind::kScalar;
      value.text = parsed.Scalar();
      value.plain = parsed.Tag() == "?";
    }
  } catch (const YAML::Exception& e) {
    errors.Add(at_value, std::string(path_text),
               fmt::format("malformed value: {} (got {})", e.msg, value_text));
    return;
  }

  // walk down a copy of the top-level entry the path is in (not of the whole tree: a study
  // applies thousands of overrides), creating missing map keys; the tree changes only if all
  // goes well
  const PathStep& first = steps->front();
  if (root.kind != TreeNode::Kind::kMap && root.kind != TreeNode::Kind::kNull) {
    errors.Add(
        at_path, std::string(path_text),
        fmt::format("is not a map, cannot set {} in it (got {})", first.key, Describe(root)));
    return;
  }
  TreeNode* const existing = root.Find(first.key);
  TreeNode entry = existing != nullptr
                       ? *existing
                       : TreeNode{TreeNode::Kind::kNull, at_path, {}, true, {}, {}, {}};
  TreeNode* node = &entry;
  std::string walked = first.key;
  for (std::size_t s = 0; s < steps->size(); ++s) {
    const PathStep& step = (*steps)[s];
    if (s > 0) {
      if (node->kind == TreeNode::Kind::kNull) {
        node->kind = TreeNode::Kind::kMap;
        node->source = at_path;
      }
      if (node->kind != TreeNode::Kind::kMap) {
        errors.Add(
            at_path, walked,
            fmt::format("is not a map, cannot set {} in it (got {})", step.key, Describe(*node)));
        return;
      }
      walked = JoinPath(walked, step.key);
      TreeNode* child = node->Find(step.key);
      if (child == nullptr) {
        node->keys.push_back(step.key);
        node->key_sources.push_back(at_path);
        node->children.push_back(TreeNode{TreeNode::Kind::kNull, at_path, {}, true, {}, {}, {}});
        child = &node->children.back();
      }
      node = child;
    }
    for (const std::size_t index : step.indexes) {
      // an absent list with a default starts as that default
      if (const auto defaults = list_defaults.find(walked);
          node->kind == TreeNode::Kind::kNull && defaults != list_defaults.end()) {
        node->kind = TreeNode::Kind::kList;
        node->source = at_path;
        for (const std::string& text : defaults->second) {
          node->children.push_back(
              TreeNode{TreeNode::Kind::kScalar, at_path, text, true, {}, {}, {}});
        }
      }
      if (node->kind != TreeNode::Kind::kList) {
        errors.Add(at_path, walked, fmt::format("is not a list (got {})", Describe(*node)));
        return;
      }
      if (index >= node->children.size()) {
        errors.Add(at_path, IndexPath(walked, index),
                   fmt::format("index out of range (got {}, the list has {} items)", index,
                               node->children.size()));
        return;
      }
      walked = IndexPath(walked, index);
      node = &node->children[index];
    }
  }

  // only single values are replaced
  if (node->kind == TreeNode::Kind::kMap || node->kind == TreeNode::Kind::kList) {
    errors.Add(at_path, walked,
               fmt::format("cannot override {} with a single value (got {})",
                           node->kind == TreeNode::Kind::kMap ? "a map" : "a list", value_text));
    return;
  }
  *node = std::move(value);
  if (existing != nullptr) {
    *existing = std::move(entry);
    return;
  }
  if (root.kind == TreeNode::Kind::kNull) {
    root.kind = TreeNode::Kind::kMap;
    root.source = at_path;
  }
  root.keys.push_back(first.key);
  root.key_sources.push_back(at_path);
  root.children.push_back(std::move(entry));
}

std::string EmitYaml(const TreeNode& root) {
  YAML::Emitter out;
  Emit(root, out);
  std::string text = out.c_str();
  if (!text.empty() && text.back() != '\n') text.push_back('\n');
  return text;
}

}  // namespace twistbench::yaml_read
