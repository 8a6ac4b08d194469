#include "sim/loader/reference_csv.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "sim/io/csv.hpp"
#include "sim/loader/yaml_tree.hpp"

namespace twistbench::yaml_read {
namespace {

constexpr std::array<std::string_view, 6> kColumns = {"t_s",       "x_m",   "y_m",
                                                      "theta_rad", "v_mps", "w_radps"};

// spreadsheet spellings of the non-finite values
bool IsNonFiniteWord(std::string_view text) {
  std::string lower;
  for (const char c : text)
    lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (!lower.empty() && (lower[0] == '+' || lower[0] == '-')) lower.erase(0, 1);
  return lower == "nan" || lower == "inf" || lower == "infinity";
}

}  // namespace

std::vector<ReferenceSample> ReadReferenceCsv(std::string_view text, const std::string& file,
                                              ErrorList& errors) {
  std::vector<ReferenceSample> rows;
  std::optional<double> last_t;
  const std::size_t errors_before = errors.errors().size();
  int line_number = 0;
  csv::ForEachLine(text, [&](int number, std::string_view line) {
    line_number = number;
    // the header, exactly
    if (number == 1) {
      if (line != kReferenceCsvHeader) {
        errors.Add(Source{file, 1, 1}, "header",
                   fmt::format("expected {} (line 1 is {})", kReferenceCsvHeader,
                               line.empty() ? "empty" : "something else"));
      }
      return true;
    }
    if (line.find_first_not_of(" \t") == std::string_view::npos) return true;

    // fields without the blanks around them, each with the column it starts at
    std::vector<csv::Field> fields = csv::SplitLine(line);
    for (csv::Field& f : fields) {
      const std::size_t lead = f.text.find_first_not_of(" \t");
      if (lead == std::string::npos) {
        f.text.clear();
        continue;
      }
      f.text.erase(0, lead);
      f.column += static_cast<int>(lead);
      f.text.erase(f.text.find_last_not_of(" \t") + 1);
    }
    if (fields.size() != kColumns.size()) {
      errors.Add(Source{file, number, 1}, "row",
                 fmt::format("expected {} fields (got {})", kColumns.size(), fields.size()));
      return true;
    }

    // six finite numbers
    std::array<double, 6> values{};
    bool row_ok = true;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const Source at{file, number, fields[i].column};
      const std::string& field = fields[i].text;
      const NumberParse parsed = ParseNumber(field, values[i]);
      if (parsed == NumberParse::kNotFinite ||
          (parsed == NumberParse::kNotANumber && IsNonFiniteWord(field))) {
        errors.Add(at, std::string(kColumns[i]),
                   "must be finite (the field is a NaN or an infinity)");
        row_ok = false;
      } else if (parsed == NumberParse::kNotANumber) {
        errors.Add(at, std::string(kColumns[i]),
                   field.empty() ? "expected a number (the field is empty)"
                                 : "expected a number (the field is not one)");
        row_ok = false;
      }
    }
    if (!row_ok) return true;

    // strictly increasing time
    if (last_t && !(values[0] > *last_t)) {
      errors.Add(Source{file, number, fields[0].column}, "t_s",
                 fmt::format("times must be strictly increasing (got {:g} after {:g})", values[0],
                             *last_t));
    }
    last_t = values[0];
    rows.push_back(
        ReferenceSample{values[0], Pose2{values[1], values[2], values[3]}, values[4], values[5]});
    return true;
  });
  if (rows.empty() && errors.errors().size() == errors_before) {
    errors.Add(Source{file, line_number + 1, 1}, "rows",
               "expected at least one data row (got none)");
  }
  return rows;
}

}  // namespace twistbench::yaml_read
