#pragma once
/// Paired statistics between two controllers over the same draws: the per-draw differences of
/// a metric, their mean, median and interquartile mean with bootstrap confidence intervals
/// (BCa by default, percentile on request; stratified when the draws come from several paths
/// or sweep points), the probability that one controller does better than the other on a draw,
/// an effect size, and a verdict that says `inconclusive` when its interval straddles zero.
/// Every metric of the table is one where lower is better. Pure computation: no files.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace twistbench {

enum class BootstrapMethod {
  kBca,  ///< bias-corrected and accelerated (Efron 1987; the jackknife gives the acceleration)
  kPercentile,  ///< the plain percentile interval
};

/// How an interval is computed.
struct BootstrapConfig {
  double level = 0.95;    ///< two-sided confidence level, in (0, 1)
  int resamples = 10000;  ///< bootstrap resamples (each stratum resampled with its own size)
  BootstrapMethod method = BootstrapMethod::kBca;
  std::uint64_t seed = 0;  ///< the resampling stream: the same seed gives the same interval
};

/// What an interval is of.
enum class Statistic {
  kMean,
  kMedian,
  kIqm,  ///< interquartile mean: the mean of the middle half (a quarter trimmed at each end)
  kP95,  ///< the 95th percentile, interpolating linearly (its interval is always a percentile one)
  kMax,  ///< the largest value (its "interval" is the value itself: no bootstrap can see beyond it)
};

/// A point estimate with its interval at BootstrapConfig::level.
struct Interval {
  double estimate = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};

/// The statistic of the values (NaN when there are none).
double StatisticOf(Statistic statistic, std::vector<double> values);

/// The jackknife of the mean, the median or the IQM (what BCa's acceleration needs): the
/// statistic of `values` with each one left out in turn, in the order of `values`; NaN for the
/// other statistics, and for fewer than two values.
std::vector<double> Jackknife(Statistic statistic, const std::vector<double>& values);

/// The strata a bootstrap resamples within: the non-empty ones, or all of them pooled into one
/// when any holds a single value (a stratum of one value cannot be resampled within).
std::vector<std::vector<double>> PoolThinStrata(std::vector<std::vector<double>> strata);

/// A bootstrap interval of `statistic` over the values of every stratum pooled, resampling
/// each stratum of PoolThinStrata(strata) with replacement at its own size (one stratum: the
/// ordinary bootstrap). The
/// tail levels are expanded for small samples (Hesterberg's expanded percentile: z becomes
/// sqrt(n / (n - 1)) t_{n-1}), then BCa-corrected. Values must be finite; empty strata are
/// ignored; no value at all gives NaN.
Interval BootstrapInterval(const std::vector<std::vector<double>>& strata, Statistic statistic,
                           const BootstrapConfig& config);

/// A verdict between A and B on a metric where lower is better.
enum class Verdict {
  kBetter,        ///< the interval of mean(A - B) lies below zero (see PairedComparison::verdict)
  kWorse,         ///< it lies above zero
  kInconclusive,  ///< it contains zero, or there are fewer pairs than MinPairsForVerdict
};

/// The fewest pairs a verdict is given from at `level`: the smallest n at which n differences
/// of one sign reject "no difference" in a two-sided sign test (6 at 95 %). Below it a bootstrap
/// interval, spanning the sample's own range, would decide from a handful of draws.
int MinPairsForVerdict(double level);

std::string_view VerdictName(Verdict verdict);

/// One draw of both controllers: their values of the metric and whether each run ended ok.
struct PairedDraw {
  double a = 0.0, b = 0.0;  ///< NaN where the metric has no value (a time never reached)
  bool a_ok = true, b_ok = true;
  int stratum = 0;  ///< the path or sweep point the draw belongs to
};

/// A against B over the same draws.
struct PairedComparison {
  int draws = 0;        ///< every draw given
  int pairs = 0;        ///< draws where both runs ended ok with a finite value: the differences
  int strata = 0;       ///< strata resampled within (1 when a stratum has a single pair)
  int a_not_ok = 0;     ///< draws where A's run did not end ok
  int b_not_ok = 0;     ///< draws where B's run did not end ok
  int undefined = 0;    ///< both ok, but a value is not finite (left out of the differences)
  double a_mean = 0.0;  ///< means over the pairs
  double b_mean = 0.0;
  Interval mean_diff;    ///< mean of A - B over the pairs
  Interval median_diff;  ///< median of A - B
  Interval iqm_diff;     ///< interquartile mean of A - B
  /// P(A better than B) over every draw: A better when lower; a run not ok ranks below every
  /// ok one, a value never reached below every finite one; ties count one half.
  Interval p_better;
  double effect_size = 0.0;  ///< d_z: mean(A - B) / std(A - B) (0 when both are 0)
  /// From mean_diff; when a run of either is not ok or a value is never reached (no value to
  /// difference), from p_better instead: better when its interval lies above one half, worse
  /// below (over `draws`, not `pairs`, then).
  Verdict verdict = Verdict::kInconclusive;
  bool by_p_better = false;  ///< the verdict is p_better's (a run was not ok, a value missing)
  /// When inconclusive, the pairs at which the current variance would make the deciding
  /// interval's half-width equal to its distance from no difference (n (h / |d|)^2, an
  /// estimate); -1 when there is no distance.
  int pairs_to_settle = 0;
};

/// The most runs a study may have: each is loaded before anything runs (about 0.1 ms each) and
/// RunBatch keeps every run's scenario in memory; and so the most draws ComparePaired() is given
/// (Python's compare_paired included), whose BCa jackknife takes time in their square.
inline constexpr std::size_t kMaxStudyRuns = 100'000;

/// Compares A with B over `draws` (each a draw both met). The bootstrap seed is `config.seed`.
PairedComparison ComparePaired(const std::vector<PairedDraw>& draws, const BootstrapConfig& config);

/// The pairs that would make the half-width of an interval now `half_width` over `pairs` pairs
/// equal `target` (it shrinks as 1/sqrt(n)): ceil(pairs (half_width / target)^2).
int PairsForHalfWidth(int pairs, double half_width, double target);

/// A seed for the bootstrap of one comparison, from a study's seed and the names it compares,
/// so that every comparison has its own stream and the same study gives the same intervals.
std::uint64_t ComparisonSeed(std::uint64_t seed, std::string_view a, std::string_view b,
                             std::string_view metric);

}  // namespace twistbench
