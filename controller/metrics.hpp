#pragma once
/// Tracking and chattering metrics of one run, computed from the per-period records.
/// Definitions are in docs/metrics.md.

#include <array>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "controller/schema_field.hpp"
#include "controller/types.hpp"

namespace twistbench {

/// What the metrics need of one control period.
struct PeriodRecord {
  double t_s = 0.0;
  std::array<double, 2> e{};  ///< [Lh_e_m, phi_e_rad]
  std::array<double, 2> s{};  ///< sliding variable
  Twist2 command;             ///< command sent (after limits)
  bool saturated = false;
};

/// Settings of the metrics.
struct MetricsConfig {
  double transient_s = 0.0;  ///< RMS, IAE, max use t >= transient_s
  std::array<double, 2> settling_band = {0.02, DegToRad(2.0)};  ///< |e_i| band [m, rad]
  std::array<double, 2> reaching_band = {0.02, 0.02};           ///< |s_i| band
  /// how long s (e) must stay in its band after entering it for the entry to count as reached
  /// (settled): 20 of the paper's periods, several times as long as s takes to cross its band
  double dwell_s = 2.0;

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(transient_s, {.key = "transient_s",
                            .unit = "s",
                            .rule = Rule::kNonNegative,
                            .doc = "RMS, IAE and max use t >= transient_s"}));
    a.Visit(F(settling_band, {.key = "settling_band",
                              .unit = "m, rad",
                              .rule = Rule::kPositive,
                              .doc = "the band of |e| for the settling time"}));
    a.Visit(F(reaching_band, {.key = "reaching_band",
                              .rule = Rule::kPositive,
                              .doc = "the band of |s| for the reaching time"}));
    a.Visit(F(dwell_s, {.key = "dwell_s",
                        .unit = "s",
                        .rule = Rule::kNonNegative,
                        .doc = "how long s (e) must stay in its band for an entry to count"}));
  }
};

/// Metrics of one error channel.
struct ChannelMetrics {
  double rms = 0.0;                   ///< sqrt(mean e^2) over t >= transient
  double iae = 0.0;                   ///< sum |e| Ts over t >= transient
  double max_abs = 0.0;               ///< max |e| over t >= transient
  double reaching_time_s = NAN;       ///< first entry of |s| into its band that stays dwell_s
  double settling_time_s = NAN;       ///< first entry of |e| into its band that stays dwell_s
  double s_last_exit_s = NAN;         ///< first t after which |s| stays in its band to the end
  double e_last_exit_s = NAN;         ///< first t after which |e| stays in its band to the end
  double s_sign_changes_per_s = 0.0;  ///< sign changes of s per second
};

/// Metrics of a run.
struct RunMetrics {
  std::array<ChannelMetrics, 2> channel;  ///< [Lh_e, phi_e]
  double tv_v_cmd_mps_per_s = 0.0;        ///< total variation of v_cmd per second, m/s per s
  double tv_w_cmd_radps_per_s = 0.0;      ///< total variation of w_cmd per second
  double rms_v_cmd_mps = 0.0;             ///< sqrt(mean v_cmd^2), m/s
  double rms_w_cmd_radps = 0.0;           ///< sqrt(mean w_cmd^2), rad/s
  double peak_v_cmd_mps = 0.0;            ///< max |v_cmd|
  double peak_w_cmd_radps = 0.0;          ///< max |w_cmd|
  double saturated_fraction = 0.0;        ///< fraction of periods with a limit active
  double duration_s = 0.0;                ///< span of the records: last t - first t
  int periods = 0;
};

/// One metric of a run, under the one name every output gives it: metrics.json, results.csv,
/// `compare` checks, study summaries and plots (`twistbench schema` prints the table; it is the
/// generated part of docs/metrics.md).
/// The tables a metric is a column or row of, beyond metrics.json and results.csv (which have
/// every metric): MetricInfo::tables.
enum MetricTables : unsigned {
  kInSummary = 1u,  ///< a study's summary.md (and its sweep points' paired comparisons, the report)
  kInCompare = 2u,  ///< compare.md's side-by-side table per scenario
};

struct MetricInfo {
  const char* name;    ///< e.g. "rms_Lh_e_m": the quantity, then its unit
  const char* unit;    ///< e.g. "m", "rad/s per s", "1" for a fraction
  const char* window;  ///< "t >= transient_s" or "whole run"
  const char* doc;     ///< how it is computed, one line of Markdown
  bool of_errors;      ///< computed from e: it has a value as the controller saw the errors
  double (*get)(const RunMetrics&);
  unsigned tables = 0;  ///< MetricTables it is shown in
};

/// The names of the metrics shown in `table` (kInSummary, kInCompare), in MetricTable()'s order.
std::vector<std::string> MetricsShownIn(MetricTables table);

/// Every metric, in output order (the table beside ComputeMetrics in metrics.cpp).
std::span<const MetricInfo> MetricTable();

/// The metric of that name, or nullptr.
const MetricInfo* FindMetric(std::string_view name);

/// Computes the metrics. Records are in time order, spaced by period_s.
RunMetrics ComputeMetrics(const std::vector<PeriodRecord>& records, const MetricsConfig& config,
                          double period_s);

}  // namespace twistbench
