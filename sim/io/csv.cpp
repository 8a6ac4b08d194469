#include "sim/io/csv.hpp"

#include <charconv>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "sim/io/read_file.hpp"

namespace twistbench::csv {

std::vector<Field> SplitLine(std::string_view line) {
  std::vector<Field> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back().text += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back().text += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(Field{std::string(), static_cast<int>(i) + 2});
    } else {
      out.back().text += c;
    }
  }
  return out;
}

std::vector<std::string> SplitLineTexts(std::string_view line) {
  std::vector<std::string> texts;
  for (Field& f : SplitLine(line)) texts.push_back(std::move(f.text));
  return texts;
}

std::string Quote(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

Columns ReadColumns(const std::string& path, const std::vector<std::string>& names) {
  Columns out;
  std::string why;
  const std::optional<std::string> read = ReadRegularFile(path, kMaxLogFileBytes, "a log", why);
  if (!read) {
    out.error = fmt::format("{}: {}", path, why);
    return out;
  }
  const std::string& text = *read;
  std::vector<std::size_t> index;
  std::size_t width = 0;
  out.values.resize(names.size());
  ForEachLine(text, [&](int number, std::string_view line) {
    if (number == 1) {
      const std::vector<std::string> header = SplitLineTexts(line);
      width = header.size();
      std::map<std::string, std::size_t, std::less<>> at;
      for (std::size_t i = 0; i < header.size(); ++i) at.emplace(header[i], i);
      std::string missing;
      for (const std::string& name : names) {
        const auto it = at.find(name);
        if (it == at.end()) {
          missing += missing.empty() ? name : ", " + name;
        } else {
          index.push_back(it->second);
        }
      }
      if (!missing.empty()) out.error = fmt::format("{}:1:1: missing columns {}", path, missing);
      return out.ok();
    }
    if (line.empty()) return true;
    const std::vector<Field> fields = SplitLine(line);
    if (fields.size() != width) {
      out.error =
          fmt::format("{}:{}:1: expected {} fields (got {})", path, number, width, fields.size());
      return false;
    }
    for (std::size_t c = 0; c < index.size(); ++c) {
      const Field& f = fields[index[c]];
      double value = 0.0;
      const char* end = f.text.data() + f.text.size();
      const auto [ptr, ec] = std::from_chars(f.text.data(), end, value);
      if (ec != std::errc() || ptr != end) {
        out.error = fmt::format("{}:{}:{}: {}: expected a number (got \"{}\")", path, number,
                                f.column, names[c], f.text);
        return false;
      }
      out.values[c].push_back(value);
    }
    return true;
  });
  if (out.ok() && text.empty()) out.error = fmt::format("{}: empty file", path);
  return out;
}

}  // namespace twistbench::csv
