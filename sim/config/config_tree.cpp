#include "sim/config/config_tree.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <utility>

#include <fmt/format.h>

#include "sim/io/escape.hpp"
#include "sim/io/read_file.hpp"

namespace twistbench {

std::string ConfigError::Format() const {
  if (key_path.empty()) return fmt::format("{}:{}:{}: {}", file, line, column, message);
  return fmt::format("{}:{}:{}: {}: {}", file, line, column, key_path, message);
}

}  // namespace twistbench

namespace twistbench::yaml_read {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

const TreeNode* TreeNode::Find(std::string_view key) const {
  if (kind != Kind::kMap) return nullptr;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i] == key) return &children[i];
  }
  return nullptr;
}

TreeNode* TreeNode::Find(std::string_view key) {
  return const_cast<TreeNode*>(std::as_const(*this).Find(key));
}

void ErrorList::Add(const Source& source, std::string key_path, std::string message) {
  errors_.push_back(ConfigError{source.file, source.line, source.column, std::move(key_path),
                                std::move(message)});
}

std::string JoinPath(std::string_view parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return fmt::format("{}.{}", parent, key);
}

std::string IndexPath(std::string_view parent, std::size_t index) {
  return fmt::format("{}[{}]", parent, index);
}

std::string Describe(const TreeNode& node) {
  switch (node.kind) {
    case TreeNode::Kind::kNull:
      return "nothing";
    case TreeNode::Kind::kMap:
      return "a map";
    case TreeNode::Kind::kList:
      return "a list";
    case TreeNode::Kind::kScalar:
      break;
  }
  return node.plain ? Excerpt(node.text) : fmt::format("\"{}\"", Excerpt(node.text));
}

std::string Excerpt(std::string_view text) {
  constexpr std::size_t kMax = 40;
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  if (text.size() > kMax) out += "...";
  return out;
}

std::optional<std::string> ReadTextFile(const std::filesystem::path& path, std::string& why) {
  return ReadRegularFile(path, kMaxTextFileBytes, "a scenario's file", why);
}

NumberParse ParseNumber(std::string_view text, double& value) {
  std::string_view body = text;
  bool negative = false;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    negative = body[0] == '-';
    body.remove_prefix(1);
  }
  // yaml 1.2 core schema specials
  if (body == ".inf" || body == ".Inf" || body == ".INF") {
    value = negative ? -INFINITY : INFINITY;
    return NumberParse::kNotFinite;
  }
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    value = NAN;
    return NumberParse::kNotFinite;
  }
  // [0-9]+(.[0-9]*)? | .[0-9]+, then ([eE][-+]?[0-9]+)?
  std::size_t i = 0;
  std::size_t mantissa_digits = 0;
  while (i < body.size() && IsDigit(body[i])) ++i, ++mantissa_digits;
  if (i < body.size() && body[i] == '.') {
    ++i;
    while (i < body.size() && IsDigit(body[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return NumberParse::kNotANumber;
  if (i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    ++i;
    if (i < body.size() && (body[i] == '+' || body[i] == '-')) ++i;
    const std::size_t exponent_start = i;
    while (i < body.size() && IsDigit(body[i])) ++i;
    if (i == exponent_start) return NumberParse::kNotANumber;
  }
  if (i != body.size()) return NumberParse::kNotANumber;
  // the text is well formed: strtod (C locale) does the conversion
  const std::string copy(text);
  errno = 0;
  value = std::strtod(copy.c_str(), nullptr);
  return std::isfinite(value) ? NumberParse::kOk : NumberParse::kNotFinite;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace twistbench::yaml_read
