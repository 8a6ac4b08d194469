#pragma once
/// Run outputs: log.csv (a row per control period), metrics.json and the effective scenario,
/// each written atomically.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "sim/run/runner.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// One column of log.csv: the one table the header, the rows, `twistbench schema` and the docs
/// come from (recorder.cpp). The last column, `active_disturbances`, is text: its `get` is null.
struct LogColumn {
  const char* name;  ///< e.g. "Lh_e_m": the quantity, then its unit
  const char* unit;
  const char* doc;  ///< one line
  double (*get)(const LogRow&);
};

/// Every column, in file order.
std::span<const LogColumn> LogColumns();

/// The header line of log.csv (without the newline).
std::string LogCsvHeader();

/// log.csv's whole text. Numbers in shortest round-trip form, so equal runs give equal bytes.
std::string FormatLogCsv(const RunResult& result);

/// metrics.json's whole text (NaN, as for a time never reached, is written as null).
std::string FormatMetricsJson(const Scenario& scenario, const RunResult& result);

/// What a run's folder holds: scenario.yaml, log.csv, metrics.json, snapshots/, plots/,
/// report.html and kFolderKindFile (`run`). A folder with anything else in it is not a run's,
/// and is never replaced by one.
const std::vector<std::string>& RunFolderEntries();

/// Writes log.csv, metrics.json, scenario.yaml (the effective scenario) and the folder's kind
/// as one set: into a
/// fresh folder that then takes `dir`'s place at once (WriteFolderAtomically), so `dir` holds
/// this run or the one before, never a mix; an earlier run's snapshots, plots and report go
/// with it.
/// A `dir` that is not a run's folder (CheckReplaceableFolder with RunFolderEntries()) is
/// refused. Returns an empty string on success, else what went wrong.
std::string WriteRunOutputs(const std::filesystem::path& dir, const Scenario& scenario,
                            const std::string& effective_yaml, const RunResult& result);

/// The files WriteRunOutputs() writes, into the staged folder `staged` (StagedFolder::path()),
/// for a caller that adds its snapshots, plots and page before committing the set.
std::string WriteRunFiles(const std::filesystem::path& staged, const Scenario& scenario,
                          const std::string& effective_yaml, const RunResult& result);

}  // namespace twistbench
