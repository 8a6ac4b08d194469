#pragma once
/// Running a study: every run on a pool of workers (one plant per worker), each finished run
/// appended durably to a journal, resumable after a kill, sliced into shards for a cluster, and
/// summarised per controller and per sweep point.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "controller/metrics.hpp"
#include "sim/study/paired_stats.hpp"
#include "sim/study/study.hpp"

namespace twistbench {

/// The metrics of one run as named numbers (the true errors; NaN where a time is never reached).
/// The names are the columns of results.csv and the names `compare` checks use.
std::vector<std::pair<std::string, double>> MetricValues(const RunMetrics& metrics);

/// A statistic of a metric over runs, as summary.json and `tune` objectives compute it: mean,
/// std (the sample standard deviation, 0 for one value), median, p95 (both interpolating
/// linearly between the sorted values), min, max. Entries that are not finite (a time never
/// reached) are skipped; NaN when none is left.
double AggregateValue(const std::string& function, std::vector<double> values);

/// The metrics summary.md tabulates (summary.json has them all), and the ones a study's report
/// shows first: the metric table's kInSummary (controller/metrics.cpp).
const std::vector<std::string>& SummaryMetrics();

/// What a column of results.csv holds, for the readers that type it (the Python module): the
/// run's identity, texts, a metric, or a swept or sampled parameter (a number, or a text where
/// the values swept are texts).
enum class ResultsColumnKind { kInteger, kText, kMetric, kParameter };

/// The kind of the results.csv column `name` (a name the header does not have is a parameter).
ResultsColumnKind KindOfResultsColumn(std::string_view name);

/// How a batch, a merge or a comparison ended.
enum class StudyOutcome {
  kOk,          ///< every run ok (compare: and every check passes)
  kRunsFailed,  ///< a run failed, diverged or lost the robot (recorded); compare: a check fails
  kBadInput,    ///< nothing was run or written (the messages say why)
  kCancelled,   ///< `cancel` was set: what finished is kept (batch: continue with resume)
  kWriteError,  ///< an output could not be written
};

/// ok, runs_failed, bad_input, cancelled, write_error: the names programs read (the Python
/// module's `outcome`).
std::string_view StudyOutcomeName(StudyOutcome outcome);

/// What a command tells its caller, instead of printing: the library does not print.
struct StudyResult {
  StudyOutcome outcome = StudyOutcome::kOk;
  std::vector<std::string> messages;  ///< one line each, for the user
  std::size_t runs = 0;               ///< runs of this study (or shard)
  std::size_t done = 0;               ///< runs whose results are kept
  int failed = 0;                     ///< runs not ok among those
};

/// Where a batch is, after each finished run and once at the end.
struct BatchProgress {
  int finished = 0;  ///< runs finished in this invocation
  int failed = 0;
  std::size_t total = 0;  ///< runs to do in this invocation
  double eta_s = 0.0;
  bool last = false;  ///< the final call
};

struct BatchOptions {
  int jobs = 0;         ///< workers; 0: every core
  int shard_index = 0;  ///< this slice: the runs whose id % shard_count == shard_index
  int shard_count = 1;
  bool resume = false;  ///< continue a journal left by an interrupted run
  std::filesystem::path out_dir;
  const std::atomic<bool>* cancel = nullptr;  ///< set it to stop after the runs in progress
  std::function<void(const BatchProgress&)> progress;  ///< called from the workers, serialised
};

/// Runs the study (or its shard) into options.out_dir: journal.csv while running, then
/// results.csv (rows by id), summary.json and summary.md. Every run is validated first (bad
/// input: nothing written).
StudyResult RunBatch(const StudySpec& study, const BatchOptions& options);

/// Reads the rows of a journal.csv or a shard's results.csv (`text`, whole lines): the first
/// line must be the study's header and every other line a whole row of a run of this study (of
/// shard `shard_index`/`shard_count`) as a run writes it, each run once. Adds the rows to `rows`
/// by run id; false with `why` ("line 7: run 3 has 12 fields, ...") at the first bad line. An
/// empty text has no rows. `batch --resume` and `merge` read through it.
bool ReadRows(const StudySpec& study, const std::vector<RunSpec>& runs, std::string_view text,
              int shard_index, int shard_count, std::map<int, std::string>& rows, std::string& why);

/// One draw of a study (a base, sweep point and sample) with every controller's run of it.
struct StudyDraw {
  int stratum = 0;    ///< its base and sweep point, numbered in the order of the rows
  std::string point;  ///< its sweep point, "key=value, ..." ("" without sweeps)
  struct Run {
    bool ok = false;                        ///< the run ended ok
    std::map<std::string, double> metrics;  ///< every metric (NaN: no value)
  };
  std::map<std::string, Run> runs;  ///< by controller
};

/// The draws of `rows` (results rows by id), in the order of their first row.
std::vector<StudyDraw> StudyDraws(const StudySpec& study, const std::map<int, std::string>& rows);

/// A against B on one metric, over the draws of a study.
struct ControllerComparison {
  std::string a, b;         ///< controllers, in the study's order (a before b)
  std::string point;        ///< "" over every draw, else the sweep point's draws only
  std::string metric;       ///< a name of the metric table
  PairedComparison result;  ///< A - B, paired by draw
};

/// Every pair of the study's controllers on every metric of the table over every draw, then,
/// for a study with sweeps, on SummaryMetrics() at each sweep point.
struct StudyComparisons {
  std::vector<ControllerComparison> comparisons;  ///< pairs in the study's order, then metrics
};

/// Compares every pair of the study's controllers over the draws in `rows` (results rows by
/// id): a draw is a base, sweep point and sample, which every controller meets with the same
/// seed; the strata are the bases and sweep points. The bootstrap follows `study.statistics`,
/// seeded from the study's seed and the names compared, so the same rows give the same numbers.
StudyComparisons CompareControllers(const StudySpec& study, const std::map<int, std::string>& rows);

/// A comparison as one JSON object (draws, pairs, the intervals, verdict, ...), the fields of
/// summary.json's `comparisons` after a, b, point and metric; a non-finite number is null.
std::string PairedComparisonJson(const PairedComparison& comparison);

/// Combines the results of shard folders into `out_dir` exactly as an unsharded run writes
/// them; bad input when a run is missing, found twice or of another study.
StudyResult MergeShards(const StudySpec& study, const std::filesystem::path& out_dir,
                        const std::vector<std::filesystem::path>& shard_dirs);

}  // namespace twistbench
