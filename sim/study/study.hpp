#pragma once
/// Studies: many runs of one or more base scenarios over sweeps (a grid over key paths),
/// Monte-Carlo samples and a list of controllers. A run is its base scenario with `--set`
/// overrides, so every run is validated exactly as `twistbench run` validates a scenario.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/loader/scenario_loader.hpp"
#include "sim/study/paired_stats.hpp"

namespace twistbench {

enum class Distribution {
  kUniform,
  kNormal,
  kLogUniform,
  kUniformInteger,  ///< a whole number from min to max, each equally likely (a path_seed)
};

/// One axis of the sweep grid: a key path and the values it takes (YAML scalars, as text).
struct SweepAxis {
  std::string key;                  ///< e.g. "parameter_errors.wheel_radius.relative"
  std::vector<std::string> values;  ///< e.g. {"-0.05", "0", "0.05"}
};

/// One Monte-Carlo parameter.
struct McParameter {
  std::string key;
  Distribution distribution = Distribution::kUniform;
  double a = 0.0;  ///< uniform, log_uniform, uniform_integer: min; normal: mean
  double b = 0.0;  ///< uniform, log_uniform, uniform_integer: max; normal: standard deviation
};

struct StudySpec {
  std::filesystem::path file;                ///< the study file
  std::string name;                          ///< [A-Za-z0-9_.-]+
  std::uint64_t seed = 0;                    ///< seeds every run and every sample
  std::vector<std::filesystem::path> bases;  ///< base scenarios (absolute)
  std::vector<std::string> controllers;      ///< controller.type values; empty: the bases' own
  std::vector<SweepAxis> sweeps;             ///< the grid, first axis slowest
  int samples = 1;                           ///< Monte-Carlo samples per grid point
  std::vector<McParameter> monte_carlo;      ///< drawn per sample
  std::vector<std::string> overrides;        ///< "key=value" for every run
  /// how the paired comparisons of the summary are computed (`statistics:`; the seed is
  /// derived from `seed` and the names compared)
  BootstrapConfig statistics;
};

/// One run of a study.
struct RunSpec {
  int id = 0;              ///< position in the enumeration (base, grid point, sample, controller)
  int base = 0;            ///< index into StudySpec::bases
  std::string controller;  ///< "" when the base's own
  int sample = 0;          ///< Monte-Carlo sample
  std::vector<std::string> parameter_values;  ///< the sweep values, then the sampled values
  std::uint64_t seed = 0;                     ///< the scenario seed of the run
  std::vector<std::string> overrides;         ///< everything set on the base, in order
};

struct StudyLoadResult {
  std::optional<StudySpec> study;
  std::vector<ConfigError> errors;
};

/// Loads and validates a study file (the same message format as scenarios), then loads every run
/// as RunBatch will: whatever is wrong with a run is reported once, at the study's own
/// file:line:col (the sweep value, override, controller or Monte-Carlo parameter at fault; an
/// error the base reports names the run's values). Refused as well: a key set twice (two
/// sweeps, a sweep and a draw, an override and a sweep), a sweep or draw of `seed` (or of
/// `controller.type` beside `controllers`), a value twice in one sweep (1 and 1.0 are the same),
/// a controller or a base twice; each message names the first occurrence and its line:col.
StudyLoadResult LoadStudy(const std::filesystem::path& file);

namespace yaml_read {
class ErrorList;
struct TreeNode;
}  // namespace yaml_read

/// Reads a `statistics:` map ({level: (0.5, 1), resamples: 200..1e6, method: bca | percentile})
/// into `out`, reporting what is wrong at its file:line:col; studies and compare suites share it.
void ReadStatistics(yaml_read::ErrorList& errors, const yaml_read::TreeNode& node,
                    BootstrapConfig& out);

/// Every run, in id order. The seed of a run and its sampled values depend on the study seed,
/// the base, the grid point and the sample, not on the controller: every controller meets the
/// same sampled plant and the same random disturbances.
std::vector<RunSpec> EnumerateRuns(const StudySpec& study);

/// The parameter column names: the sweep keys, then the Monte-Carlo keys.
std::vector<std::string> ParameterNames(const StudySpec& study);

/// What the runs of `study` depend on, a line each (`which` names the study): their bases,
/// overrides and seeds; their records, the numbers each runs with, its overrides and defaults
/// included (LoadResult::effective_yaml, its file paths as file names); and the files they
/// read, by content. A batch or tune resumed on a folder must have the same (fingerprint.txt), so
/// that no folder mixes runs of two versions of a scenario, or of two versions' defaults.
std::string StudyFingerprint(const StudySpec& study, std::string_view which = "study");

}  // namespace twistbench
