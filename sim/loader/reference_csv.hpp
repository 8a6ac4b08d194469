#pragma once
/// Internal to sim/loader: strict reading of a reference table from CSV text.

#include <string>
#include <string_view>
#include <vector>

#include "controller/types.hpp"
#include "sim/loader/yaml_tree.hpp"

namespace twistbench::yaml_read {

/// The header a reference CSV file must start with, exactly.
inline constexpr std::string_view kReferenceCsvHeader = "t_s,x_m,y_m,theta_rad,v_mps,w_radps";

/// Parses a reference table: the header line, then rows of six finite numbers with strictly
/// increasing times (blank lines are skipped). Every problem is reported against `file` as
/// `file:LINE:COL: column: message`, the column being the field's first character. Returns the
/// rows read (meaningful only when no error was added).
std::vector<ReferenceSample> ReadReferenceCsv(std::string_view text, const std::string& file,
                                              ErrorList& errors);

}  // namespace twistbench::yaml_read
