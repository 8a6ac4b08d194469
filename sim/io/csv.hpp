#pragma once
/// The one CSV reader and field writer: reference tables, log.csv read back by `render`, and a
/// study's journal, shards and results. RFC 4180 quoting within a line (a field in double
/// quotes may hold commas and doubled quotes); records never span lines, as every file
/// twistbench reads is written one record per line.

#include <string>
#include <string_view>
#include <vector>

namespace twistbench::csv {

/// One field of a line, unquoted, and the 1-based column of its first character in the line.
struct Field {
  std::string text;
  int column = 1;
};

/// The fields of one line (without its end of line). An empty line is one empty field.
std::vector<Field> SplitLine(std::string_view line);

/// The fields' texts only.
std::vector<std::string> SplitLineTexts(std::string_view line);

/// `text` as a field: as is, or in double quotes (quotes doubled) when it holds a comma, a
/// quote or an end of line.
std::string Quote(std::string_view text);

/// Calls `visit(line_number, line)` for every line of `text` (1-based numbers, the end of line
/// and a trailing '\r' removed). A final line without an end of line counts; an empty text is
/// one empty line. `visit` returns false to stop.
template <class Visit>
void ForEachLine(std::string_view text, Visit&& visit) {
  std::size_t start = 0;
  int number = 0;
  while (true) {
    std::size_t end = text.find('\n', start);
    const bool last = end == std::string_view::npos;
    if (last) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!visit(++number, line)) return;
    if (last || end + 1 == text.size()) return;
    start = end + 1;
  }
}

/// Numeric columns of a CSV file with a header line, by name.
struct Columns {
  std::vector<std::vector<double>> values;  ///< one per name asked for, a value per row
  std::string error;                        ///< "FILE:LINE:COL: ..." when not ok
  bool ok() const { return error.empty(); }
};

/// Reads the columns `names` of `path` (its first line the header; blank lines skipped). A
/// missing column, a row of another width or a field that is not a number is an error naming
/// the file, line and column.
Columns ReadColumns(const std::string& path, const std::vector<std::string>& names);

}  // namespace twistbench::csv
