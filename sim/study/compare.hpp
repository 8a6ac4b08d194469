#pragma once
/// `twistbench compare`: a suite of scenarios run with two or more controllers, a side-by-side
/// table, and a verdict against checks written in the suite, such as
/// `stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s` or `stsmc.rms_Lh_e_m <= 0.02`.

#include <atomic>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/io/escape.hpp"  // MarkdownCell, XmlEscape: what compare's files are escaped by
#include "sim/loader/scenario_loader.hpp"
#include "sim/run/runner.hpp"
#include "sim/study/batch.hpp"
#include "sim/study/expression.hpp"
#include "sim/study/paired_stats.hpp"
#include "sim/study/study.hpp"

namespace twistbench {

/// A check of one scenario's runs: a comparison (sim/study/expression.hpp) of expressions whose
/// atoms are `controller.metric`, such as `stsmc.rms_Lh_e_m <= 0.5 * smc.rms_Lh_e_m`.
using Check = Comparison;

/// Parses a check. On failure returns nullopt with `why` and the offset of the problem.
std::optional<Check> ParseCheck(const std::string& text, std::string& why, std::size_t& offset);

/// The controller and the metric an atom `controller.metric` names.
std::pair<std::string, std::string> ControllerMetricOf(const Atom& atom);

/// metrics[controller][metric] of one scenario.
using ControllerMetrics = std::map<std::string, std::map<std::string, double>>;

/// Evaluates a check; false when it fails or a value is missing or not finite.
bool EvaluateCheck(const Check& check, const ControllerMetrics& metrics, double& lhs, double& rhs);

/// A check judged over a study's draws rather than on one run: either paired, `A.m < B.m`
/// (each side an expression, as in a Check; per draw lhs - rhs, passing only when the interval
/// of its mean lies on the check's side of zero), or a statistic of one controller's metric over
/// the draws, `p95(stsmc.max_Lh_e_m) <= 0.2` (passing when the interval's far bound holds).
struct DistributionCheck {
  std::string text;
  Comparator op = Comparator::kLessEqual;  ///< never ==: an interval never equals
  std::string function;                    ///< "" (paired), or mean, median, iqm, p95, max
  Check paired;                            ///< the paired form
  std::string controller, metric;          ///< the statistic's form
  double threshold = 0.0;                  ///< the statistic's form: the number it is compared with
};

/// Parses a distribution check; nullopt with `why` and the offset of the problem.
std::optional<DistributionCheck> ParseDistributionCheck(const std::string& text, std::string& why,
                                                        std::size_t& offset);

struct CompareSuite {
  std::filesystem::path file;
  std::string name;
  std::vector<std::filesystem::path> scenarios;  ///< absolute
  std::vector<std::string> controllers;          ///< at least two
  std::vector<std::string> overrides;
  std::vector<Check> checks;
  /// the study whose draws the distribution checks are judged over (absolute; empty: none)
  std::filesystem::path study;
  std::vector<DistributionCheck> distribution_checks;
};

struct CompareLoadResult {
  std::optional<CompareSuite> suite;
  std::vector<ConfigError> errors;
};

CompareLoadResult LoadCompareSuite(const std::filesystem::path& file);

/// One run of a suite: one scenario with one controller.
struct CompareRun {
  std::string controller;             ///< the controller's name, as in the suite
  RunStatus status = RunStatus::kOk;  ///< how the run ended
  std::string reason;                 ///< why, when not ok
  double wall_time_s = 0.0;           ///< wall-clock time of the run, s
};

/// One check on one scenario.
struct CompareCheckResult {
  std::string text;                  ///< the check as written in the suite
  std::string op;                    ///< "<=", "<", ">=", ">", "=="
  double lhs = 0.0, rhs = 0.0;       ///< its two sides; NaN where a value is missing
  bool pass = false;                 ///< it holds (false when a value is missing or not finite)
  std::vector<std::string> metrics;  ///< the metrics it names, each once, in order
  std::vector<std::string> not_ok;   ///< the controllers it names whose run did not end ok
};

/// A scenario of the suite with every controller, and its checks.
struct CompareScenarioResult {
  std::string name;                        ///< the scenario's path from the suite's folder
  std::vector<CompareRun> runs;            ///< one per controller, in the suite's order
  ControllerMetrics metrics;               ///< of the runs that ended ok
  std::vector<CompareCheckResult> checks;  ///< one per check, in the suite's order
};

/// One distribution check over the study's draws.
struct CompareDistributionResult {
  std::string text;        ///< the check as written
  std::string op;          ///< "<=", "<", ">=", ">"
  int draws = 0;           ///< draws with every run the check names
  int used = 0;            ///< of them, the ones it is judged over (runs ok, values finite)
  int strata = 0;          ///< strata resampled within
  Interval interval;       ///< of mean(lhs - rhs) (paired), or of the statistic
  double threshold = 0.0;  ///< 0 for a paired check (the difference is compared with zero)
  bool pass = false;
  std::string why;  ///< what it found, one line (why it fails, or that it holds)
};

/// The draws a suite's distribution checks are judged over.
struct CompareDraws {
  std::string study;   ///< the study's name ("" when the suite has none)
  std::string folder;  ///< where its results are, from the comparison's folder ("draws")
  int runs = 0;        ///< the study's runs
  int not_ok = 0;      ///< runs that did not end ok (each fails the comparison)
  double level = 0.95;
  std::vector<CompareDistributionResult> checks;  ///< one per distribution check, in order
};

/// Everything a comparison found, in the suite's order: what compare.md, JUnit XML and the
/// markdown table are written from.
struct CompareReport {
  std::string suite;                             ///< the suite's name
  std::vector<std::string> controllers;          ///< the suite's controllers
  std::vector<CompareScenarioResult> scenarios;  ///< one per scenario
  CompareDraws draws;                            ///< the distribution checks, if any
  double wall_time_s = 0.0;                      ///< wall-clock time of the whole comparison, s
};

/// True when every run ended ok and every check holds (the draws' runs and distribution checks
/// too): compare's verdict.
bool ComparePasses(const CompareReport& report);

struct CompareResult {
  StudyOutcome outcome = StudyOutcome::kOk;  ///< ok: every run ok and every check holds
  std::string markdown;                      ///< compare.md: the side-by-side table and verdict
  CompareReport report;                      ///< what was found (empty when cancelled)
  std::vector<std::string> messages;
};

/// What a comparison's folder holds (with its `.lock` and kFolderKindFile, `compare`).
const std::vector<std::string>& CompareFolderEntries();

/// Runs the suite on `jobs` workers (0: every core) and writes compare.md and compare.json into
/// `out_dir`; the study of the distribution checks runs as a batch into `out_dir`/draws. First,
/// before any run, `out_dir` is made (or taken, when it is a comparison's, or empty), locked and
/// marked as a comparison's; a folder of another kind, or holding what a comparison does not
/// write, is refused (bad input, nothing run).
CompareResult RunCompare(const CompareSuite& suite, const std::filesystem::path& out_dir, int jobs,
                         const std::atomic<bool>* cancel = nullptr);

/// compare.md: per scenario the side-by-side table of the controllers' metrics, then the
/// verdict, a row per scenario (every run ok) and per check and scenario, with each
/// controller's value of the metrics the check names, its two sides and pass or **FAIL**.
/// GitHub-flavoured markdown, for a pull-request comment or a job summary.
std::string CompareMarkdown(const CompareReport& report);

/// compare.json: the report as data (suite, controllers, verdict, and per scenario its runs,
/// every metric of each run that ended ok, and its checks; a missing or non-finite number is
/// null), written beside compare.md; `twistbench report` makes the comparison's page from it.
std::string CompareJson(const CompareReport& report);

/// JUnit XML of the report: <testsuites> for the suite, a <testsuite> per scenario, in it a
/// <testcase> per run ("run CONTROLLER": a <failure> when it diverged or lost the robot, an
/// <error> when it failed) and per check (a <failure> when it does not hold, carrying every
/// controller's value of the metrics it names and both sides; an <error> when a run it names
/// did not end ok). Times in seconds: a run's wall-clock time, a scenario's the sum of its runs.
std::string CompareJunitXml(const CompareReport& report);

/// The files compare writes for CI systems besides compare.md; an empty path: not written.
struct CompareReportFiles {
  std::filesystem::path junit;     ///< CompareJunitXml()
  std::filesystem::path markdown;  ///< CompareMarkdown(), as compare.md
};

/// Writes the report's files, each atomically (missing folders above them are made). Returns
/// what went wrong, a message per file that could not be written.
std::vector<std::string> WriteCompareReportFiles(const CompareReport& report,
                                                 const CompareReportFiles& files);

}  // namespace twistbench
