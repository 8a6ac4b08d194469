#include "controller/metrics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

std::vector<PeriodRecord> Records(int n, double ts) {
  std::vector<PeriodRecord> r(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) r[k].t_s = k * ts;
  return r;
}

TEST(MetricsTest, ErrorStatisticsAfterTransient) {
  auto r = Records(10, 0.5);  // t = 0 .. 4.5
  for (int k = 0; k < 10; ++k) r[k].e = {k < 4 ? 10.0 : (k % 2 ? 0.3 : -0.4), 0.0};
  MetricsConfig config;
  config.transient_s = 2.0;  // keeps k = 4..9: -0.4, 0.3, -0.4, 0.3, -0.4, 0.3
  const RunMetrics m = ComputeMetrics(r, config, 0.5);
  EXPECT_NEAR(m.channel[0].rms, std::sqrt((3 * 0.16 + 3 * 0.09) / 6.0), 1e-15);
  EXPECT_NEAR(m.channel[0].iae, 0.5 * (3 * 0.4 + 3 * 0.3), 1e-15);
  EXPECT_DOUBLE_EQ(m.channel[0].max_abs, 0.4);
  EXPECT_EQ(m.periods, 10);
}

// the reaching phase: the first entry into the band that lasts dwell_s; a later excursion (a
// corner) moves the last exit, not the reaching time
TEST(MetricsTest, ReachingTimeIsTheFirstEntryThatLastsTheDwell) {
  auto r = Records(10, 1.0);
  const double s0[] = {1.0, 0.01, 0.5, 0.01, -0.01, 0.0, 0.3, 0.01, 0.01, 0.01};
  const double s1[] = {1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.01, -0.01};
  for (int k = 0; k < 10; ++k) r[k].s = {s0[k], s1[k]};
  MetricsConfig config;  // dwell 2 s, band 0.02
  RunMetrics m = ComputeMetrics(r, config, 1.0);
  EXPECT_DOUBLE_EQ(m.channel[0].reaching_time_s, 3.0);    // t = 1 left at t = 2; 3, 4, 5 stay
  EXPECT_DOUBLE_EQ(m.channel[0].s_last_exit_s, 7.0);      // back out at t = 6
  EXPECT_TRUE(std::isnan(m.channel[1].reaching_time_s));  // inside for 1 s when the run ends
  EXPECT_DOUBLE_EQ(m.channel[1].s_last_exit_s, 8.0);
  config.dwell_s = 0.0;  // the first sample inside
  m = ComputeMetrics(r, config, 1.0);
  EXPECT_DOUBLE_EQ(m.channel[0].reaching_time_s, 1.0);
  EXPECT_DOUBLE_EQ(m.channel[1].reaching_time_s, 8.0);
  config.dwell_s = 1.0;
  EXPECT_DOUBLE_EQ(ComputeMetrics(r, config, 1.0).channel[1].reaching_time_s, 8.0);
}

// settling is the same rule on e, with the settling band
TEST(MetricsTest, SettlingTimeIsTheFirstEntryOfEThatLastsTheDwell) {
  auto r = Records(8, 0.5);
  const double e0[] = {0.3, 0.01, 0.01, 0.01, 0.01, 0.01, 0.05, 0.0};
  for (int k = 0; k < 8; ++k) r[k].e = {e0[k], 0.0};
  const RunMetrics m = ComputeMetrics(r, MetricsConfig{}, 0.5);
  EXPECT_DOUBLE_EQ(m.channel[0].settling_time_s, 0.5);  // 0.5 .. 2.5 s inside
  EXPECT_DOUBLE_EQ(m.channel[0].e_last_exit_s, 3.5);
  EXPECT_DOUBLE_EQ(m.channel[1].settling_time_s, 0.0);
}

TEST(MetricsTest, ChatteringCountsTotalVariationAndSignChanges) {
  auto r = Records(5, 0.1);
  const double v[] = {0.0, 0.2, -0.1, -0.1, 0.3};
  const double s[] = {1.0, -1.0, 0.0, 1.0, 1.0};  // +, -, 0, +: two changes
  for (int k = 0; k < 5; ++k) {
    r[k].command.v_mps = v[k];
    r[k].s = {s[k], 0.0};
  }
  const RunMetrics m = ComputeMetrics(r, MetricsConfig{}, 0.1);
  // five samples 0.1 s apart span 0.4 s
  EXPECT_NEAR(m.tv_v_cmd_mps_per_s, (0.2 + 0.3 + 0.0 + 0.4) / 0.4, 1e-12);
  EXPECT_NEAR(m.channel[0].s_sign_changes_per_s, 2.0 / 0.4, 1e-12);
  EXPECT_EQ(m.channel[1].s_sign_changes_per_s, 0.0);
  EXPECT_DOUBLE_EQ(m.peak_v_cmd_mps, 0.3);
}

TEST(MetricsTest, EmptyWindowIsUndefinedNotZero) {
  auto r = Records(5, 0.1);
  MetricsConfig config;
  config.transient_s = 10.0;  // after the last record
  const RunMetrics m = ComputeMetrics(r, config, 0.1);
  EXPECT_TRUE(std::isnan(m.channel[0].rms));
  EXPECT_TRUE(std::isnan(m.tv_w_cmd_radps_per_s));
  EXPECT_EQ(m.periods, 5);
}

TEST(MetricsTest, SaturatedFraction) {
  auto r = Records(4, 0.1);
  r[1].saturated = r[2].saturated = true;
  EXPECT_DOUBLE_EQ(ComputeMetrics(r, MetricsConfig{}, 0.1).saturated_fraction, 0.5);
}

}  // namespace
}  // namespace twistbench
