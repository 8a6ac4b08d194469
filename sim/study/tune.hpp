#pragma once
/// `twistbench tune TUNE.yaml`: key paths (gains, or any scalar a scenario has) tuned within
/// bounds to minimise an objective over a study's runs, under constraints, with NLopt: a global
/// derivative-free method, then a local one from the best point found. Every candidate runs the
/// same study, so every candidate meets the same Monte-Carlo samples (common random numbers).
/// Each evaluation is a synced line of history.csv; `--resume` replays it, so a tune killed at
/// any point ends as the uninterrupted one does (docs/tune.md).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "sim/study/batch.hpp"
#include "sim/study/expression.hpp"
#include "sim/study/study.hpp"

namespace twistbench {

/// An aggregate of one metric over a study's runs, mean(rms_Lh_e_m), p95(tv_w_cmd_radps_per_s):
/// an atom of the tune's expressions (sim/study/expression.hpp), its function one of
/// AggregateFunctions() and its name a metric of MetricTable().
using Aggregate = Atom;

/// mean, std, median, p95, min, max.
const std::vector<std::string>& AggregateFunctions();

/// Parses an objective: an expression of aggregates and numbers. On failure nullopt with `why`
/// and the 0-based offset of the problem.
std::optional<Expression> ParseObjective(std::string_view text, std::string& why,
                                         std::size_t& offset);

/// `lhs op rhs` over aggregates, with op one of <=, <, >=, >.
struct Constraint : Comparison {
  /// How far it is from holding: 0 when it holds, else |lhs - rhs| (NaN stays NaN).
  double Violation(const std::map<Aggregate, double>& values) const;
};

/// Parses a constraint; on failure nullopt with `why` and the offset of the problem.
std::optional<Constraint> ParseConstraint(std::string_view text, std::string& why,
                                          std::size_t& offset);

/// One tuned key path.
struct TuneParameter {
  std::string key;              ///< e.g. "controller.ke[0]"
  double min = 0.0, max = 0.0;  ///< bounds, min < max
  bool log = false;             ///< scale: log (min > 0): searched in log(value)
  std::optional<double> start;  ///< where the local method starts without a global phase
};

/// An NLopt method by name, with its budget.
struct TunePhase {
  std::string
      algorithm;  ///< global: crs2, direct, isres, none; local: bobyqa, neldermead, sbplx, none
  int evaluations = 0;  ///< its budget (maxeval)
};

struct TuneSpec {
  std::filesystem::path file;
  std::string name;
  StudySpec study;                   ///< every candidate runs it
  std::optional<StudySpec> holdout;  ///< the best is run on it once, to check overfitting
  std::vector<TuneParameter> parameters;
  Expression objective;
  std::vector<Constraint> constraints;
  TunePhase global{"crs2", 40};
  TunePhase local{"bobyqa", 30};
  std::uint64_t seed = 1;  ///< NLopt's random seed (crs2, isres)
};

struct TuneLoadResult {
  std::optional<TuneSpec> tune;
  std::vector<ConfigError> errors;
};

/// Loads and validates a tune file: every problem at once, `file:line:col: key.path: ...`; an
/// objective or constraint that does not parse points at the character at fault. Each
/// parameter's key must load on the study's bases at both bounds and be one the study neither
/// sweeps, draws nor overrides.
TuneLoadResult LoadTune(const std::filesystem::path& file);

/// One candidate evaluated on a study.
struct TuneEvaluation {
  int index = 0;             ///< 0-based, in the order NLopt asked
  std::string phase;         ///< the global or local algorithm's name
  std::vector<double> x;     ///< the parameters' values
  int runs = 0, not_ok = 0;  ///< the study's runs, those not ok (failed, diverged, lost)
  std::map<Aggregate, double> aggregates;
  double objective = 0.0;  ///< the objective (NaN when it could not be computed)
  double violation = 0.0;  ///< the constraints' summed violation
  bool feasible = false;   ///< every run ok, objective finite, every constraint holds
  double penalized = 0.0;  ///< what NLopt minimises: objective, or a penalty above any
};

/// A candidate's value on `study` with `overrides` added to every run: its runs on the worker
/// pool (`jobs`, 0: every core), then the aggregates, objective and constraints. Throws
/// std::runtime_error when a run's scenario does not load (it loaded at LoadTune).
TuneEvaluation EvaluateCandidate(const TuneSpec& tune, const StudySpec& study,
                                 const std::vector<std::string>& overrides, int jobs,
                                 const std::atomic<bool>* cancel);

/// The parameters' overrides for `x`: "key=value", the value printed to round-trip exactly.
std::vector<std::string> TuneOverrides(const TuneSpec& tune, const std::vector<double>& x);

struct TuneProgress {
  int evaluations = 0;  ///< done so far (replayed ones included)
  int budget = 0;       ///< global + local evaluations
  const TuneEvaluation* last = nullptr;
  const TuneEvaluation* best = nullptr;  ///< the best feasible one so far, or nullptr
  bool replayed = false;                 ///< `last` came from the journal
};

struct TuneOptions {
  std::filesystem::path out_dir;
  int jobs = 0;
  bool resume = false;
  const std::atomic<bool>* cancel = nullptr;
  std::function<void(const TuneProgress&)> progress;
};

struct TuneResult {
  StudyOutcome outcome = StudyOutcome::kOk;  ///< ok; kRunsFailed: no feasible candidate
  std::vector<TuneEvaluation> history;
  std::optional<TuneEvaluation> best;
  std::optional<TuneEvaluation> holdout;           ///< the best on the holdout study
  std::optional<TuneEvaluation> baseline;          ///< the study as it is, nothing tuned
  std::optional<TuneEvaluation> baseline_holdout;  ///< the holdout study as it is
  std::vector<std::string> messages;
};

/// Runs the tune: journals every evaluation in OUT/history.csv (replayed under `resume`), then
/// evaluates the best on the holdout study and both studies untuned, and writes OUT/best.yaml.
TuneResult RunTune(const TuneSpec& tune, const TuneOptions& options);

}  // namespace twistbench
