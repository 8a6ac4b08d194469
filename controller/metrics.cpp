#include "controller/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "controller/check.hpp"

namespace twistbench {

namespace {

// first time after which |value(k)| stays within band to the end; NaN if the last is outside
template <typename Get>
double FirstTimeStayingWithin(const std::vector<PeriodRecord>& records, double band, Get get) {
  double t = NAN;
  for (auto it = records.rbegin(); it != records.rend(); ++it) {
    if (!(std::abs(get(*it)) <= band)) break;
    t = it->t_s;
  }
  return t;
}

// the first t_k at which |value| enters the band and then stays in it for dwell_s (every sample
// up to t_k + dwell_s inside; a run that ends inside before dwell_s has passed does not count);
// NaN if no entry lasts
template <typename Get>
double FirstEntryStaying(const std::vector<PeriodRecord>& records, double band, double dwell_s,
                         Get get) {
  std::size_t entry = records.size();  // the start of the current stay inside, if any
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (!(std::abs(get(records[k])) <= band)) {
      entry = records.size();
      continue;
    }
    if (entry == records.size()) entry = k;
    if (records[k].t_s - records[entry].t_s >= dwell_s - 1e-9) return records[entry].t_s;
  }
  return NAN;
}

}  // namespace

RunMetrics ComputeMetrics(const std::vector<PeriodRecord>& records, const MetricsConfig& config,
                          double period_s) {
  TB_DEMAND(period_s > 0.0);
  RunMetrics m;
  m.periods = static_cast<int>(records.size());
  if (records.empty()) return m;
  // the span of the samples: a 40 s run logs t = 0 .. 40, 401 periods, 40 s
  m.duration_s = records.back().t_s - records.front().t_s;

  // whole-run figures: peaks, saturation, reaching and settling
  int saturated = 0;
  for (const PeriodRecord& r : records) {
    m.peak_v_cmd_mps = std::max(m.peak_v_cmd_mps, std::abs(r.command.v_mps));
    m.peak_w_cmd_radps = std::max(m.peak_w_cmd_radps, std::abs(r.command.w_radps));
    saturated += r.saturated ? 1 : 0;
  }
  m.saturated_fraction = static_cast<double>(saturated) / static_cast<double>(records.size());
  for (int i = 0; i < 2; ++i) {
    const auto s = [i](const PeriodRecord& r) { return r.s[i]; };
    const auto e = [i](const PeriodRecord& r) { return r.e[i]; };
    m.channel[i].reaching_time_s =
        FirstEntryStaying(records, config.reaching_band[i], config.dwell_s, s);
    m.channel[i].settling_time_s =
        FirstEntryStaying(records, config.settling_band[i], config.dwell_s, e);
    m.channel[i].s_last_exit_s = FirstTimeStayingWithin(records, config.reaching_band[i], s);
    m.channel[i].e_last_exit_s = FirstTimeStayingWithin(records, config.settling_band[i], e);
  }

  // steady-window figures: t >= transient_s
  const auto first = std::find_if(records.begin(), records.end(), [&](const PeriodRecord& r) {
    return r.t_s >= config.transient_s - 1e-12;
  });
  const auto n = static_cast<double>(records.end() - first);
  if (n == 0) {
    // nothing after the transient: the window's figures are undefined, not zero
    for (ChannelMetrics& c : m.channel) c.rms = c.iae = c.max_abs = c.s_sign_changes_per_s = NAN;
    m.tv_v_cmd_mps_per_s = m.tv_w_cmd_radps_per_s = m.rms_v_cmd_mps = m.rms_w_cmd_radps = NAN;
    return m;
  }
  // rates per second of the window the samples span (n samples, n - 1 periods); a window of
  // one sample has no rate
  const double window_s = (n - 1.0) * period_s;
  std::array<double, 2> sum_sq{}, sum_abs{}, max_abs{}, sign_changes{};
  std::array<double, 2> last_sign{};
  double tv_v = 0.0, tv_w = 0.0, sq_v = 0.0, sq_w = 0.0;
  for (auto it = first; it != records.end(); ++it) {
    for (int i = 0; i < 2; ++i) {
      const double a = std::abs(it->e[i]);
      sum_sq[i] += a * a;
      sum_abs[i] += a;
      max_abs[i] = std::max(max_abs[i], a);
      // sign changes skip exact zeros: +, 0, - counts once
      const double sg = Sign(it->s[i]);
      if (sg != 0.0) {
        if (last_sign[i] != 0.0 && sg != last_sign[i]) sign_changes[i] += 1.0;
        last_sign[i] = sg;
      }
    }
    sq_v += it->command.v_mps * it->command.v_mps;
    sq_w += it->command.w_radps * it->command.w_radps;
    if (it != first) {
      tv_v += std::abs(it->command.v_mps - (it - 1)->command.v_mps);
      tv_w += std::abs(it->command.w_radps - (it - 1)->command.w_radps);
    }
  }
  for (int i = 0; i < 2; ++i) {
    m.channel[i].rms = std::sqrt(sum_sq[i] / n);
    m.channel[i].iae = sum_abs[i] * period_s;
    m.channel[i].max_abs = max_abs[i];
    m.channel[i].s_sign_changes_per_s = window_s > 0.0 ? sign_changes[i] / window_s : NAN;
  }
  m.tv_v_cmd_mps_per_s = window_s > 0.0 ? tv_v / window_s : NAN;
  m.tv_w_cmd_radps_per_s = window_s > 0.0 ? tv_w / window_s : NAN;
  m.rms_v_cmd_mps = std::sqrt(sq_v / n);
  m.rms_w_cmd_radps = std::sqrt(sq_w / n);
  return m;
}

namespace {

constexpr const char* kWindow = "t >= transient_s";
constexpr const char* kWholeRun = "whole run";

constexpr MetricInfo kMetrics[] = {
    {"rms_Lh_e_m", "m", kWindow, "`sqrt(mean(Lh_e^2))`", true,
     [](const RunMetrics& m) { return m.channel[0].rms; }, kInSummary | kInCompare},
    {"max_Lh_e_m", "m", kWindow, "`max |Lh_e|`", true,
     [](const RunMetrics& m) { return m.channel[0].max_abs; }, kInSummary | kInCompare},
    {"iae_Lh_e_m_s", "m s", kWindow, "`sum(|Lh_e|) Ts`, the integral of the absolute error", true,
     [](const RunMetrics& m) { return m.channel[0].iae; }},
    {"rms_phi_e_rad", "rad", kWindow, "`sqrt(mean(phi_e^2))`", true,
     [](const RunMetrics& m) { return m.channel[1].rms; }, kInSummary | kInCompare},
    {"max_phi_e_rad", "rad", kWindow, "`max |phi_e|`", true,
     [](const RunMetrics& m) { return m.channel[1].max_abs; }, kInCompare},
    {"iae_phi_e_rad_s", "rad s", kWindow, "`sum(|phi_e|) Ts`", true,
     [](const RunMetrics& m) { return m.channel[1].iae; }},
    {"reaching_time_s1_s", "s", kWholeRun,
     "the reaching phase: the first `t_k` at which `|s1|` enters `reaching_band[0]` and then "
     "stays inside for `dwell_s` (default 2 s); `null` if no entry lasts. A sampled sign law "
     "zig-zags about `s = 0` with amplitude about `K Ts`, so the band must be larger than that "
     "(default 0.02, twice `K Ts` for `K = 0.1`)",
     false, [](const RunMetrics& m) { return m.channel[0].reaching_time_s; }, kInCompare},
    {"reaching_time_s2_s", "s", kWholeRun, "the same for `s2` and `reaching_band[1]`", false,
     [](const RunMetrics& m) { return m.channel[1].reaching_time_s; }, kInCompare},
    {"settling_time_Lh_e_s", "s", kWholeRun,
     "the first `t_k` at which `|Lh_e|` enters `settling_band[0]` (default 0.02 m) and then stays "
     "inside for `dwell_s`; `null` if no entry lasts",
     true, [](const RunMetrics& m) { return m.channel[0].settling_time_s; }, kInCompare},
    {"settling_time_phi_e_s", "s", kWholeRun,
     "the same for `|phi_e|` and `settling_band[1]` (default 2 deg)", true,
     [](const RunMetrics& m) { return m.channel[1].settling_time_s; }, kInCompare},
    {"last_exit_s1_s", "s", kWholeRun,
     "the first `t_k` after which `|s1|` stays within `reaching_band[0]` to the end of the run "
     "(its last exit from the band); `null` if the last period is outside. On a path with "
     "corners this is the last corner, not the reaching phase",
     false, [](const RunMetrics& m) { return m.channel[0].s_last_exit_s; }},
    {"last_exit_s2_s", "s", kWholeRun, "the same for `s2` and `reaching_band[1]`", false,
     [](const RunMetrics& m) { return m.channel[1].s_last_exit_s; }},
    {"last_exit_Lh_e_s", "s", kWholeRun,
     "the first `t_k` after which `|Lh_e|` stays within `settling_band[0]` to the end", true,
     [](const RunMetrics& m) { return m.channel[0].e_last_exit_s; }},
    {"last_exit_phi_e_s", "s", kWholeRun, "the same for `|phi_e|` and `settling_band[1]`", true,
     [](const RunMetrics& m) { return m.channel[1].e_last_exit_s; }},
    {"sign_changes_s1_per_s", "1/s", kWindow,
     "sign changes of `s1` (exact zeros skipped: `+, 0, -` counts once) per second", false,
     [](const RunMetrics& m) { return m.channel[0].s_sign_changes_per_s; }},
    {"sign_changes_s2_per_s", "1/s", kWindow, "the same for `s2`", false,
     [](const RunMetrics& m) { return m.channel[1].s_sign_changes_per_s; }, kInCompare},
    {"tv_v_cmd_mps_per_s", "m/s per s", kWindow,
     "total variation of the sent `v_cmd`, `sum |v_k - v_{k-1}|`, per second: chattering", false,
     [](const RunMetrics& m) { return m.tv_v_cmd_mps_per_s; }, kInCompare},
    {"tv_w_cmd_radps_per_s", "rad/s per s", kWindow, "the same for `w_cmd`", false,
     [](const RunMetrics& m) { return m.tv_w_cmd_radps_per_s; }, kInSummary | kInCompare},
    {"rms_v_cmd_mps", "m/s", kWindow, "`sqrt(mean(v_cmd^2))`: control effort", false,
     [](const RunMetrics& m) { return m.rms_v_cmd_mps; }, kInCompare},
    {"rms_w_cmd_radps", "rad/s", kWindow, "`sqrt(mean(w_cmd^2))`", false,
     [](const RunMetrics& m) { return m.rms_w_cmd_radps; }, kInCompare},
    {"peak_v_cmd_mps", "m/s", kWholeRun, "`max |v_cmd|`", false,
     [](const RunMetrics& m) { return m.peak_v_cmd_mps; }},
    {"peak_w_cmd_radps", "rad/s", kWholeRun, "`max |w_cmd|`", false,
     [](const RunMetrics& m) { return m.peak_w_cmd_radps; }},
    {"saturated_fraction", "1", kWholeRun,
     "fraction of periods in which a `controller.limits` entry was active", false,
     [](const RunMetrics& m) { return m.saturated_fraction; }, kInCompare},
};

}  // namespace

std::vector<std::string> MetricsShownIn(MetricTables table) {
  std::vector<std::string> names;
  for (const MetricInfo& m : kMetrics) {
    if ((m.tables & table) != 0) names.emplace_back(m.name);
  }
  return names;
}

std::span<const MetricInfo> MetricTable() { return kMetrics; }

const MetricInfo* FindMetric(std::string_view name) {
  for (const MetricInfo& m : kMetrics) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

}  // namespace twistbench
