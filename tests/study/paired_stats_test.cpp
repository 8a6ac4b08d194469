#include "sim/study/paired_stats.hpp"

#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

// draws of A and B where A - B is normal(mean, sd) and B's own spread is large (pairing removes it)
std::vector<PairedDraw> NormalDraws(std::mt19937_64& rng, int n, double mean, double sd,
                                    int strata = 1) {
  std::normal_distribution<double> diff(mean, sd), level(1.0, 0.5);
  std::vector<PairedDraw> draws;
  for (int i = 0; i < n; ++i) {
    PairedDraw d;
    d.b = level(rng);
    d.a = d.b + diff(rng);
    d.stratum = i % strata;
    draws.push_back(d);
  }
  return draws;
}

BootstrapConfig Config(std::uint64_t seed, int resamples = 2000) {
  BootstrapConfig c;
  c.resamples = resamples;
  c.seed = seed;
  return c;
}

// each leave-one-out statistic read off the sorted values equals the statistic recomputed
// without that value, for every size from 2 (the IQM's cut changes at each multiple of four,
// the median's form with the parity) and with ties
TEST(PairedStatsTest, JackknifeEqualsEachStatisticRecomputedWithoutItsValue) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<int> tie(0, 5);
  std::normal_distribution<double> spread(0.3, 2.0);
  for (int n = 2; n <= 41; ++n) {
    std::vector<double> values;
    for (int i = 0; i < n; ++i) values.push_back(i % 3 == 0 ? tie(rng) : spread(rng));
    for (Statistic statistic : {Statistic::kMean, Statistic::kMedian, Statistic::kIqm}) {
      const std::vector<double> jack = Jackknife(statistic, values);
      ASSERT_EQ(jack.size(), values.size());
      for (int leave = 0; leave < n; ++leave) {
        std::vector<double> rest = values;
        rest.erase(rest.begin() + leave);
        EXPECT_NEAR(jack[leave], StatisticOf(statistic, rest), 1e-12)
            << "n = " << n << ", leaving out " << leave << ", statistic "
            << static_cast<int>(statistic);
      }
    }
  }
  EXPECT_TRUE(std::isnan(Jackknife(Statistic::kP95, {1.0, 2.0})[0]));
  EXPECT_TRUE(std::isnan(Jackknife(Statistic::kMedian, {1.0})[0]));
}

TEST(PairedStatsTest, StatisticsOfKnownValues) {
  EXPECT_DOUBLE_EQ(StatisticOf(Statistic::kMean, {1, 2, 3, 10}), 4.0);
  EXPECT_DOUBLE_EQ(StatisticOf(Statistic::kMedian, {10, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(StatisticOf(Statistic::kMedian, {5, 1, 3}), 3.0);
  // the middle half of 1..8 is 3..6 (two cut at each end)
  EXPECT_DOUBLE_EQ(StatisticOf(Statistic::kIqm, {8, 1, 2, 3, 4, 5, 6, 7}), 4.5);
  EXPECT_TRUE(std::isnan(StatisticOf(Statistic::kMean, {})));
  // 0..20: the 95th percentile is at 19, the largest 20 (and its interval is itself)
  std::vector<double> ramp;
  for (int i = 0; i <= 20; ++i) ramp.push_back(20 - i);
  EXPECT_DOUBLE_EQ(StatisticOf(Statistic::kP95, ramp), 19.0);
  EXPECT_DOUBLE_EQ(StatisticOf(Statistic::kMax, ramp), 20.0);
  const Interval max = BootstrapInterval({ramp}, Statistic::kMax, BootstrapConfig{});
  EXPECT_EQ(max.lo, 20.0);
  EXPECT_EQ(max.hi, 20.0);
  const Interval p95 = BootstrapInterval({ramp}, Statistic::kP95, BootstrapConfig{});
  EXPECT_LE(p95.lo, 19.0);
  EXPECT_GE(p95.hi, 19.0);
  EXPECT_LE(p95.hi, 20.0);
}

// the coverage of the 95 % interval of the mean difference, over many synthetic studies with a
// known difference: near 95 %. 400 studies give a binomial standard error of 1.1 %; the bounds
// are about four of them (BCa's coverage at n = 30 is known to run a little under the level)
TEST(PairedStatsTest, IntervalCoversTheTrueDifferenceAtItsLevel) {
  for (BootstrapMethod method : {BootstrapMethod::kBca, BootstrapMethod::kPercentile}) {
    std::mt19937_64 rng(7);
    int covered = 0;
    const int studies = 400;
    for (int k = 0; k < studies; ++k) {
      BootstrapConfig c = Config(1000 + k);
      c.method = method;
      const PairedComparison p = ComparePaired(NormalDraws(rng, 30, 0.1, 0.2), c);
      covered += p.mean_diff.lo <= 0.1 && 0.1 <= p.mean_diff.hi ? 1 : 0;
    }
    const double coverage = static_cast<double>(covered) / studies;
    std::cout << "coverage of the 95 % interval, method " << static_cast<int>(method) << ": "
              << coverage << "\n";
    EXPECT_GT(coverage, 0.90) << "method " << static_cast<int>(method);
    EXPECT_LT(coverage, 0.985) << "method " << static_cast<int>(method);
  }
}

// skewed differences (exponential, mean 1 shifted to 0.3): where BCa's corrections matter
TEST(PairedStatsTest, IntervalCoversASkewedDifference) {
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> e(1.0);
  int covered = 0;
  const int studies = 400;
  for (int k = 0; k < studies; ++k) {
    std::vector<PairedDraw> draws;
    for (int i = 0; i < 40; ++i) draws.push_back({e(rng) - 0.7, 0.0});
    const PairedComparison p = ComparePaired(draws, Config(5000 + k));
    covered += p.mean_diff.lo <= 0.3 && 0.3 <= p.mean_diff.hi ? 1 : 0;
  }
  const double coverage = static_cast<double>(covered) / studies;
  std::cout << "coverage of the 95 % BCa interval, skewed differences: " << coverage << "\n";
  EXPECT_GT(coverage, 0.89);
  EXPECT_LT(coverage, 0.985);
}

// a stratified bootstrap over strata of very different levels: pairing and stratifying keep the
// interval of the difference as narrow as the differences' own spread
TEST(PairedStatsTest, StratifiedIntervalCoversAcrossStrata) {
  std::mt19937_64 rng(3);
  int covered = 0;
  const int studies = 300;
  for (int k = 0; k < studies; ++k) {
    std::vector<PairedDraw> draws = NormalDraws(rng, 36, -0.05, 0.1, 3);
    for (PairedDraw& d : draws) {
      d.a += 10.0 * d.stratum;
      d.b += 10.0 * d.stratum;
    }
    const PairedComparison p = ComparePaired(draws, Config(9000 + k));
    EXPECT_EQ(p.strata, 3);
    covered += p.mean_diff.lo <= -0.05 && -0.05 <= p.mean_diff.hi ? 1 : 0;
  }
  const double coverage = static_cast<double>(covered) / studies;
  std::cout << "coverage of the 95 % BCa interval, three strata: " << coverage << "\n";
  EXPECT_GT(coverage, 0.89);
  EXPECT_LT(coverage, 0.99);
}

TEST(PairedStatsTest, AZeroDifferenceIsInconclusive) {
  // differences symmetric about zero: the mean is exactly 0 and every interval holds it
  std::vector<PairedDraw> draws;
  for (int i = 1; i <= 20; ++i) {
    draws.push_back({1.0 + 0.01 * i, 1.0});
    draws.push_back({1.0 - 0.01 * i, 1.0});
  }
  const PairedComparison p = ComparePaired(draws, Config(1));
  EXPECT_EQ(p.verdict, Verdict::kInconclusive);
  EXPECT_NEAR(p.mean_diff.estimate, 0.0, 1e-12);
  EXPECT_LT(p.mean_diff.lo, 0.0);
  EXPECT_GT(p.mean_diff.hi, 0.0);
  EXPECT_DOUBLE_EQ(p.p_better.estimate, 0.5);
  EXPECT_EQ(p.pairs_to_settle, -1);  // no number of draws settles a zero difference
  // and over many noisy studies with no difference, a verdict is declared about 5 % of the time
  std::mt19937_64 rng(5);
  int decided = 0;
  for (int k = 0; k < 300; ++k) {
    decided += ComparePaired(NormalDraws(rng, 25, 0.0, 0.3), Config(100 + k)).verdict !=
                       Verdict::kInconclusive
                   ? 1
                   : 0;
  }
  EXPECT_LT(decided, 30);  // 10 %: the expected 15 plus four standard errors
}

TEST(PairedStatsTest, ALargeDifferenceIsDecided) {
  std::mt19937_64 rng(9);
  const PairedComparison better = ComparePaired(NormalDraws(rng, 20, -0.5, 0.2), Config(2));
  EXPECT_EQ(better.verdict, Verdict::kBetter);
  EXPECT_LT(better.mean_diff.hi, 0.0);
  EXPECT_GT(better.p_better.estimate, 0.95);
  EXPECT_LT(better.effect_size, -1.5);
  const PairedComparison worse = ComparePaired(NormalDraws(rng, 20, 0.5, 0.2), Config(2));
  EXPECT_EQ(worse.verdict, Verdict::kWorse);
  EXPECT_GT(worse.mean_diff.lo, 0.0);
  EXPECT_EQ(worse.pairs_to_settle, 0);
}

// pairing is what makes a small difference visible: unpaired, B's spread would hide it
TEST(PairedStatsTest, PairingRemovesTheSharedSpread) {
  std::mt19937_64 rng(21);
  const PairedComparison p = ComparePaired(NormalDraws(rng, 30, -0.05, 0.02), Config(3));
  EXPECT_EQ(p.verdict, Verdict::kBetter);
  EXPECT_GT(p.b_mean - p.a_mean, 0.03);
  EXPECT_LT(p.mean_diff.hi - p.mean_diff.lo, 0.03);  // B's own spread is 0.5
}

TEST(PairedStatsTest, RunsNotOkRankLastAndLeaveTheDifferences) {
  std::vector<PairedDraw> draws = {
      {0.1, 0.2, true, true},   // A better
      {0.3, 0.2, true, true},   // B better
      {0.5, 0.1, true, false},  // B lost: A better, no difference
      {NAN, 0.4, true, true},   // A never reached: B better, undefined difference
      {NAN, NAN, true, true},   // neither reached: a tie
  };
  const PairedComparison p = ComparePaired(draws, Config(4));
  EXPECT_EQ(p.draws, 5);
  EXPECT_EQ(p.pairs, 2);
  EXPECT_EQ(p.b_not_ok, 1);
  EXPECT_EQ(p.a_not_ok, 0);
  EXPECT_EQ(p.undefined, 2);
  EXPECT_DOUBLE_EQ(p.p_better.estimate, (1 + 0 + 1 + 0 + 0.5) / 5.0);
  EXPECT_NEAR(p.mean_diff.estimate, 0.0, 1e-12);
  EXPECT_TRUE(p.by_p_better);
}

// where runs are lost, the mean of the rest says nothing about them: P(A better) decides
TEST(PairedStatsTest, LostRunsMakePBetterTheVerdict) {
  std::vector<PairedDraw> draws;
  // A is a little better on the 10 draws both finish, but is lost on 6 more that B finishes
  for (int i = 0; i < 10; ++i) draws.push_back({0.10 + 0.001 * i, 0.11 + 0.001 * i});
  for (int i = 0; i < 6; ++i) draws.push_back({0.5, 0.2, false, true});
  const PairedComparison p = ComparePaired(draws, Config(6));
  EXPECT_LT(p.mean_diff.hi, 0.0);  // the differences alone would say better
  EXPECT_TRUE(p.by_p_better);
  EXPECT_DOUBLE_EQ(p.p_better.estimate, 10.0 / 16.0);
  EXPECT_EQ(p.verdict, Verdict::kInconclusive) << p.p_better.lo << " " << p.p_better.hi;
  // lost on every draw: worse
  std::vector<PairedDraw> all_lost(8, PairedDraw{0.5, 0.2, false, true});
  EXPECT_EQ(ComparePaired(all_lost, Config(6)).verdict, Verdict::kWorse);
}

TEST(PairedStatsTest, TheSameSeedGivesTheSameInterval) {
  std::mt19937_64 rng(1);
  const std::vector<PairedDraw> draws = NormalDraws(rng, 15, 0.1, 0.3);
  const PairedComparison a = ComparePaired(draws, Config(42));
  const PairedComparison b = ComparePaired(draws, Config(42));
  const PairedComparison c = ComparePaired(draws, Config(43));
  EXPECT_EQ(a.mean_diff.lo, b.mean_diff.lo);
  EXPECT_EQ(a.mean_diff.hi, b.mean_diff.hi);
  EXPECT_NE(a.mean_diff.lo, c.mean_diff.lo);
  EXPECT_NE(ComparisonSeed(1, "stsmc", "smc", "rms_Lh_e_m"),
            ComparisonSeed(1, "smc", "stsmc", "rms_Lh_e_m"));
}

// an inconclusive comparison asks for more draws than it has, about as many as its variance
// implies: with 10 draws of a difference of 0.05 +- 0.4 (d_z 0.125), the t test's rule of thumb
// (n = (2 / d_z)^2 = 256 for a 95 % interval's reach to equal the mean) is the order to expect
TEST(PairedStatsTest, AnInconclusiveComparisonSaysHowManyDrawsWouldSettleIt) {
  std::mt19937_64 rng(1);  // a sample whose interval holds zero (most do: 0.05 is small)
  const PairedComparison p = ComparePaired(NormalDraws(rng, 10, 0.05, 0.4), Config(5));
  ASSERT_EQ(p.verdict, Verdict::kInconclusive);
  EXPECT_GT(p.pairs_to_settle, 10);
  EXPECT_LT(p.pairs_to_settle, 1000);
}

TEST(PairedStatsTest, DrawsForAPrecision) {
  EXPECT_EQ(PairsForHalfWidth(20, 0.02, 0.01), 80);  // halving the width takes four times the draws
  EXPECT_EQ(PairsForHalfWidth(20, 0.005, 0.01), 20);  // already there
  EXPECT_EQ(PairsForHalfWidth(20, 0.01, 0.0), -1);
}

TEST(PairedStatsTest, AHandfulOfPairsIsInconclusive) {
  EXPECT_EQ(MinPairsForVerdict(0.95), 6);
  EXPECT_EQ(MinPairsForVerdict(0.99), 8);
  std::vector<PairedDraw> draws;
  for (int i = 0; i < 5; ++i) draws.push_back({0.1 + 0.01 * i, 0.5});
  EXPECT_EQ(ComparePaired(draws, Config(1)).verdict, Verdict::kInconclusive);
  draws.push_back({0.1, 0.5});
  EXPECT_EQ(ComparePaired(draws, Config(1)).verdict, Verdict::kBetter);
}

// strata of one pair each (a sweep with one draw per point) are not resampled within, which
// would give every resample the same mean: the pairs are then pooled
TEST(PairedStatsTest, SingletonStrataArePooled) {
  std::mt19937_64 rng(2);
  std::vector<PairedDraw> draws = NormalDraws(rng, 12, 0.0, 0.3, 12);
  const PairedComparison p = ComparePaired(draws, Config(8));
  EXPECT_EQ(p.strata, 1);
  EXPECT_LT(p.mean_diff.lo, p.mean_diff.estimate - 0.05);
  EXPECT_GT(p.mean_diff.hi, p.mean_diff.estimate + 0.05);
}

TEST(PairedStatsTest, OnePairIsInconclusive) {
  const PairedComparison p = ComparePaired({{0.1, 0.5}}, Config(1));
  EXPECT_EQ(p.pairs, 1);
  EXPECT_EQ(p.verdict, Verdict::kInconclusive);
  const PairedComparison none = ComparePaired({}, Config(1));
  EXPECT_EQ(none.pairs, 0);
  EXPECT_TRUE(std::isnan(none.mean_diff.estimate));
  EXPECT_EQ(none.verdict, Verdict::kInconclusive);
}

}  // namespace
}  // namespace twistbench
