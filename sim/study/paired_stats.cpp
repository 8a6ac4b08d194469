#include "sim/study/paired_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace twistbench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// splitmix64: a small generator whose stream is the same on every platform
class Stream {
 public:
  explicit Stream(std::uint64_t seed) : state_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // an index in [0, n) from 53 random bits scaled by n: one multiplication where a modulo is a
  // division (the bootstrap's inner loop); IEEE arithmetic gives the same index everywhere
  std::size_t Below(std::size_t n) {
    const double u = static_cast<double>(Next() >> 11) * 0x1.0p-53;  // [0, 1)
    return std::min(static_cast<std::size_t>(u * static_cast<double>(n)), n - 1);
  }

 private:
  std::uint64_t state_;
};

// the statistic of values already sorted
double SortedStatistic(Statistic statistic, const std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n == 0) return kNaN;
  switch (statistic) {
    case Statistic::kMean:
      return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(n);
    case Statistic::kMedian:
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    case Statistic::kIqm: {
      // scipy's trim_mean(x, 0.25), as rliable computes the interquartile mean
      const std::size_t cut = n / 4;
      return std::accumulate(v.begin() + static_cast<long>(cut), v.end() - static_cast<long>(cut),
                             0.0) /
             static_cast<double>(n - 2 * cut);
    }
    case Statistic::kP95: {
      const double pos = 0.95 * static_cast<double>(n - 1);
      const auto lo = static_cast<std::size_t>(std::floor(pos));
      const std::size_t hi = std::min(lo + 1, n - 1);
      return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
    }
    case Statistic::kMax:
      return v.back();
  }
  return kNaN;
}

// the statistic of values in any order, selecting rather than sorting (the bootstrap's inner
// loop: nth_element is linear where a sort is n log n)
double Of(Statistic statistic, std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n == 0) return kNaN;
  const auto at = [&](std::size_t k) { return v.begin() + static_cast<long>(k); };
  switch (statistic) {
    case Statistic::kMean:
      return SortedStatistic(statistic, v);
    case Statistic::kMedian: {
      std::nth_element(v.begin(), at(n / 2), v.end());
      const double upper = v[n / 2];
      return n % 2 ? upper : 0.5 * (*std::max_element(v.begin(), at(n / 2)) + upper);
    }
    case Statistic::kIqm: {
      // the middle half: what lies between the cut-th and the (n - cut)-th smallest
      const std::size_t cut = n / 4;
      if (cut > 0) {
        std::nth_element(v.begin(), at(cut), v.end());
        std::nth_element(at(cut), at(n - cut), v.end());
      }
      return std::accumulate(at(cut), at(n - cut), 0.0) / static_cast<double>(n - 2 * cut);
    }
    case Statistic::kP95: {
      const double pos = 0.95 * static_cast<double>(n - 1);
      const auto lo = static_cast<std::size_t>(std::floor(pos));
      std::nth_element(v.begin(), at(lo), v.end());
      const double below = v[lo];
      const double above = lo + 1 < n ? *std::min_element(at(lo + 1), v.end()) : below;
      return below + (pos - static_cast<double>(lo)) * (above - below);
    }
    case Statistic::kMax:
      return *std::max_element(v.begin(), v.end());
  }
  return kNaN;
}

// the q-quantile of sorted values, interpolating linearly (type 7)
double Quantile(const std::vector<double>& sorted, double q) {
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace

double StatisticOf(Statistic statistic, std::vector<double> values) {
  return Of(statistic, values);
}

// from the values sorted once, each leave-one-out statistic is read off in constant time (the
// median's middle, the IQM's middle half from prefix sums): n log n, not the n^2 of recomputing
// each (100,000 pairs once took over two minutes)
std::vector<double> Jackknife(Statistic statistic, const std::vector<double>& all) {
  const std::size_t n = all.size();
  if (n < 2) return std::vector<double>(n, kNaN);  // nothing left to take a statistic of
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return all[i] < all[j]; });
  std::vector<double> sorted(n);
  for (std::size_t k = 0; k < n; ++k) sorted[k] = all[order[k]];
  // prefix[k]: the sum of the k smallest, in long double so that differences of sums stay exact
  // to a double's precision
  std::vector<long double> prefix(n + 1, 0.0L);
  for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + sorted[k];
  const std::size_t m = n - 1;  // the values left
  // the k-th smallest of those left when the one at sorted rank r is out
  const auto left = [&](std::size_t r, std::size_t k) { return sorted[k < r ? k : k + 1]; };
  // the sum of the left values of ranks [a, b)
  const auto sum_left = [&](std::size_t r, std::size_t a, std::size_t b) {
    const std::size_t lo = a < r ? a : a + 1, hi = b <= r ? b : b + 1;
    long double sum = prefix[hi] - prefix[lo];
    if (r >= lo && r < hi) sum -= sorted[r];
    return sum;
  };
  std::vector<double> jack(n);
  for (std::size_t r = 0; r < n; ++r) {
    double value = kNaN;
    switch (statistic) {
      case Statistic::kMean:
        value = static_cast<double>(sum_left(r, 0, m) / static_cast<long double>(m));
        break;
      case Statistic::kMedian:
        value = m % 2 ? left(r, m / 2) : 0.5 * (left(r, m / 2 - 1) + left(r, m / 2));
        break;
      case Statistic::kIqm: {
        const std::size_t cut = m / 4;
        value =
            static_cast<double>(sum_left(r, cut, m - cut) / static_cast<long double>(m - 2 * cut));
        break;
      }
      case Statistic::kP95:
      case Statistic::kMax:
        break;  // never asked: no BCa for a quantile, no interval for the maximum
    }
    jack[order[r]] = value;
  }
  return jack;
}

std::vector<std::vector<double>> PoolThinStrata(std::vector<std::vector<double>> strata) {
  std::erase_if(strata, [](const auto& v) { return v.empty(); });
  if (std::any_of(strata.begin(), strata.end(), [](const auto& v) { return v.size() < 2; })) {
    std::vector<double> all;
    for (const auto& v : strata) all.insert(all.end(), v.begin(), v.end());
    strata = {std::move(all)};
  }
  return strata;
}

Interval BootstrapInterval(const std::vector<std::vector<double>>& given, Statistic statistic,
                           const BootstrapConfig& config) {
  // a stratum of one value cannot be resampled within: then the values are not stratified
  const std::vector<std::vector<double>> strata = PoolThinStrata(given);
  std::vector<double> all;
  for (const auto& s : strata) all.insert(all.end(), s.begin(), s.end());
  Interval out;
  {
    std::vector<double> copy = all;
    out.estimate = Of(statistic, copy);
  }
  if (all.empty()) return {kNaN, kNaN, kNaN};
  out.lo = out.hi = out.estimate;
  if (all.size() < 2 || statistic == Statistic::kMax) return out;

  // the bootstrap distribution: every stratum resampled at its own size, then pooled
  Stream stream(config.seed);
  std::vector<double> theta(static_cast<std::size_t>(std::max(config.resamples, 1)));
  std::vector<double> resample(all.size());
  for (double& t : theta) {
    std::size_t k = 0;
    for (const auto& s : strata) {
      for (std::size_t i = 0; i < s.size(); ++i) resample[k++] = s[stream.Below(s.size())];
    }
    t = Of(statistic, resample);
  }
  std::sort(theta.begin(), theta.end());
  if (theta.front() == theta.back()) return out;  // no spread: the interval is the point
  // the tail levels, expanded for small samples (Hesterberg's expanded percentile interval:
  // z replaced by sqrt(n / (n - 1)) t_{n-1}, since the bootstrap's spread is that of a sample
  // of n, which runs narrow: at n = 5 the plain 95 % interval covers a normal mean 83 % of the
  // time)
  const boost::math::normal normal;
  const double n = static_cast<double>(all.size());
  const double z_alpha =
      std::sqrt(n / (n - 1.0)) *
      boost::math::quantile(boost::math::students_t(n - 1.0), 0.5 * (1.0 - config.level));
  const double alpha = boost::math::cdf(normal, z_alpha);
  double q_lo = alpha, q_hi = 1.0 - alpha;

  // a quantile's jackknife is too coarse for BCa's acceleration: percentile intervals for p95
  if (config.method == BootstrapMethod::kBca && statistic != Statistic::kP95) {
    // bias correction: where the estimate falls in its bootstrap distribution
    const auto below = std::lower_bound(theta.begin(), theta.end(), out.estimate) - theta.begin();
    const auto not_above =
        std::upper_bound(theta.begin(), theta.end(), out.estimate) - theta.begin();
    const double share =
        (static_cast<double>(below) + 0.5 * static_cast<double>(not_above - below)) /
        static_cast<double>(theta.size());
    // acceleration: the skewness of the jackknife, each value left out in turn
    const std::vector<double> jack = Jackknife(statistic, all);
    const double jack_mean =
        std::accumulate(jack.begin(), jack.end(), 0.0) / static_cast<double>(jack.size());
    double num = 0.0, den = 0.0;
    for (double j : jack) {
      const double d = jack_mean - j;
      num += d * d * d;
      den += d * d;
    }
    const double a = den > 0.0 ? num / (6.0 * std::pow(den, 1.5)) : 0.0;
    // the estimate at an end of its bootstrap distribution: the bias as large as B resamples
    // can show, not none
    const double b = static_cast<double>(theta.size());
    const double z0 = boost::math::quantile(normal, std::clamp(share, 0.5 / b, 1.0 - 0.5 / b));
    const auto adjusted = [&](double z_q) {
      const double z = z0 + z_q;
      // past the pole of the acceleration's correction the tail would flip: keep it in its tail
      const double denominator = std::max(1.0 - a * z, 1e-3);
      return boost::math::cdf(normal, z0 + z / denominator);
    };
    q_lo = adjusted(z_alpha);
    q_hi = adjusted(-z_alpha);
  }
  out.lo = Quantile(theta, q_lo);
  out.hi = Quantile(theta, q_hi);
  return out;
}

std::string_view VerdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::kBetter:
      return "better";
    case Verdict::kWorse:
      return "worse";
    case Verdict::kInconclusive:
      return "inconclusive";
  }
  return "inconclusive";
}

PairedComparison ComparePaired(const std::vector<PairedDraw>& draws,
                               const BootstrapConfig& config) {
  PairedComparison out;
  out.draws = static_cast<int>(draws.size());
  // strata in order of first appearance
  std::vector<int> ids;
  const auto index_of = [&](int stratum) {
    const auto it = std::find(ids.begin(), ids.end(), stratum);
    if (it != ids.end()) return static_cast<std::size_t>(it - ids.begin());
    ids.push_back(stratum);
    return ids.size() - 1;
  };
  std::vector<std::vector<double>> diffs, wins;
  double sum_a = 0.0, sum_b = 0.0;
  // the rank of one side's value: not ok below every ok run, never below every finite value
  const auto rank = [](bool ok, double x) { return !ok ? 2 : std::isfinite(x) ? 0 : 1; };
  for (const PairedDraw& d : draws) {
    out.a_not_ok += d.a_ok ? 0 : 1;
    out.b_not_ok += d.b_ok ? 0 : 1;
    const std::size_t s = index_of(d.stratum);
    diffs.resize(ids.size());
    wins.resize(ids.size());
    // P(A better): by rank, then by value
    const int ra = rank(d.a_ok, d.a), rb = rank(d.b_ok, d.b);
    double win = 0.5;
    if (ra != rb) {
      win = ra < rb ? 1.0 : 0.0;
    } else if (ra == 0 && d.a != d.b) {
      win = d.a < d.b ? 1.0 : 0.0;
    }
    wins[s].push_back(win);
    if (!d.a_ok || !d.b_ok) continue;
    if (!std::isfinite(d.a) || !std::isfinite(d.b)) {
      ++out.undefined;
      continue;
    }
    diffs[s].push_back(d.a - d.b);
    sum_a += d.a;
    sum_b += d.b;
    ++out.pairs;
  }
  // a stratum of one pair cannot be resampled within: then the pairs are not stratified
  diffs = PoolThinStrata(std::move(diffs));
  wins = PoolThinStrata(std::move(wins));
  out.strata = static_cast<int>(diffs.size());
  const double n = out.pairs;
  out.a_mean = out.pairs ? sum_a / n : kNaN;
  out.b_mean = out.pairs ? sum_b / n : kNaN;
  // each statistic its own stream, so that adding one leaves the others' intervals as they were
  BootstrapConfig c = config;
  c.seed = config.seed ^ 0x6D65616EULL;
  out.mean_diff = BootstrapInterval(diffs, Statistic::kMean, c);
  c.seed = config.seed ^ 0x6D656469ULL;
  out.median_diff = BootstrapInterval(diffs, Statistic::kMedian, c);
  c.seed = config.seed ^ 0x69716DULL;
  out.iqm_diff = BootstrapInterval(diffs, Statistic::kIqm, c);
  c.seed = config.seed ^ 0x77696EULL;
  out.p_better = BootstrapInterval(wins, Statistic::kMean, c);

  // effect size d_z over the pairs
  double ss = 0.0;
  for (const auto& s : diffs) {
    for (double x : s) ss += (x - out.mean_diff.estimate) * (x - out.mean_diff.estimate);
  }
  const double sd = out.pairs > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  out.effect_size = sd > 0.0 ? out.mean_diff.estimate / sd : 0.0;

  const int enough = MinPairsForVerdict(config.level);
  // a run not ok, or a value never reached, has no value to difference: where there is one,
  // P(A better), which ranks it last, decides (above one half better, below worse); else the
  // mean difference does
  out.by_p_better = out.a_not_ok + out.b_not_ok + out.undefined > 0;
  const Interval& decides = out.by_p_better ? out.p_better : out.mean_diff;
  const double zero = out.by_p_better ? 0.5 : 0.0;
  const int count = out.by_p_better ? out.draws : out.pairs;
  const double sign = out.by_p_better ? -1.0 : 1.0;  // P above one half is A better
  if (count >= enough && sign * (decides.hi - zero) < 0.0 && sign * (decides.lo - zero) < 0.0) {
    out.verdict = Verdict::kBetter;
  } else if (count >= enough && sign * (decides.lo - zero) > 0.0 &&
             sign * (decides.hi - zero) > 0.0) {
    out.verdict = Verdict::kWorse;
  }
  if (out.verdict == Verdict::kInconclusive && count >= 2) {
    // the interval's reach from the estimate towards no difference, which must shrink below
    // the estimate's distance from it (the interval need not be symmetric)
    const double d = decides.estimate - zero;
    const double h = d > 0.0 ? decides.estimate - decides.lo : decides.hi - decides.estimate;
    const int k = d != 0.0 && h > 0.0 ? PairsForHalfWidth(count, h, std::abs(d)) : -1;
    out.pairs_to_settle = k < 0 ? -1 : std::max({enough, count + 1, k});
  }
  return out;
}

int MinPairsForVerdict(double level) {
  // the smallest n whose unanimous signs a two-sided sign test rejects: 2 0.5^n < 1 - level
  int n = 1;
  while (2.0 * std::pow(0.5, n) >= 1.0 - level && n < 64) ++n;
  return n;
}

int PairsForHalfWidth(int pairs, double half_width, double target) {
  if (!(target > 0.0) || !std::isfinite(half_width)) return -1;
  const double n =
      std::ceil(static_cast<double>(pairs) * (half_width / target) * (half_width / target));
  return n > 1e9 ? -1 : std::max(pairs, static_cast<int>(n));
}

std::uint64_t ComparisonSeed(std::uint64_t seed, std::string_view a, std::string_view b,
                             std::string_view metric) {
  // FNV-1a over the names, mixed with the seed
  std::uint64_t h = 0xcbf29ce484222325ULL ^ seed;
  for (std::string_view part : {a, b, metric}) {
    for (unsigned char c : part) h = (h ^ c) * 0x100000001b3ULL;
    h = (h ^ 0xFF) * 0x100000001b3ULL;
  }
  return h;
}

}  // namespace twistbench
