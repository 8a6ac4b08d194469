#include "sim/io/csv.hpp"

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

}  // namespace twistbench::csv
