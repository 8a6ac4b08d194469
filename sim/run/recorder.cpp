#include "sim/run/recorder.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>

#include <fmt/compile.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sim/io/atomic_file.hpp"

namespace twistbench {

namespace {

// NaN and inf are not JSON: null
nlohmann::ordered_json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

}  // namespace

namespace {

using R = const LogRow&;
constexpr LogColumn kColumns[] = {
    {"t_s", "s", "time of the period, k Ts", [](R r) { return r.t_s; }},
    {"x_m", "m", "true pose of the axle centre in W", [](R r) { return r.true_pose.x_m; }},
    {"y_m", "m", "", [](R r) { return r.true_pose.y_m; }},
    {"theta_rad", "rad", "", [](R r) { return r.true_pose.theta_rad; }},
    {"xd_m", "m", "the virtual robot's pose (the reference)",
     [](R r) { return r.reference.pose.x_m; }},
    {"yd_m", "m", "", [](R r) { return r.reference.pose.y_m; }},
    {"thetad_rad", "rad", "", [](R r) { return r.reference.pose.theta_rad; }},
    {"vd_mps", "m/s", "the virtual robot's velocity", [](R r) { return r.reference.v_mps; }},
    {"wd_radps", "rad/s", "", [](R r) { return r.reference.w_radps; }},
    {"x_fb_m", "m", "the pose the controller was given", [](R r) { return r.feedback_pose.x_m; }},
    {"y_fb_m", "m", "", [](R r) { return r.feedback_pose.y_m; }},
    {"theta_fb_rad", "rad", "", [](R r) { return r.feedback_pose.theta_rad; }},
    {"Lh_m", "m", "true distance to the virtual robot (eq. 3)",
     [](R r) { return r.true_error.Lh_m; }},
    {"phi_rad", "rad", "true bearing", [](R r) { return r.true_error.phi_rad; }},
    {"Lh_e_m", "m", "true formation errors: what the metrics measure",
     [](R r) { return r.true_error.e(0); }},
    {"phi_e_rad", "rad", "", [](R r) { return r.true_error.e(1); }},
    {"s1", "m", "sliding variable (eq. 14), the controller's", [](R r) { return r.control.s[0]; }},
    {"s2", "rad", "", [](R r) { return r.control.s[1]; }},
    {"sigma1", "m/s", "STSMC's sigma (eq. 13)", [](R r) { return r.control.sigma[0]; }},
    {"sigma2", "rad/s", "", [](R r) { return r.control.sigma[1]; }},
    {"u1_1", "m/s", "the law's output u1", [](R r) { return r.control.u1[0]; }},
    {"u1_2", "rad/s", "", [](R r) { return r.control.u1[1]; }},
    {"v_raw_mps", "m/s", "u_c of eq. (11) before the limits",
     [](R r) { return r.control.command_unsaturated.v_mps; }},
    {"w_raw_radps", "rad/s", "", [](R r) { return r.control.command_unsaturated.w_radps; }},
    {"v_cmd_mps", "m/s", "the command sent, after the limits",
     [](R r) { return r.control.command.v_mps; }},
    {"w_cmd_radps", "rad/s", "", [](R r) { return r.control.command.w_radps; }},
    {"wR_cmd_radps", "rad/s", "wheel commands of eq. (18)",
     [](R r) { return r.control.wheels.right_radps; }},
    {"wL_cmd_radps", "rad/s", "", [](R r) { return r.control.wheels.left_radps; }},
    {"v_robot_mps", "m/s", "true body velocity (before this period's command)",
     [](R r) { return r.robot_twist.v_mps; }},
    {"w_robot_radps", "rad/s", "", [](R r) { return r.robot_twist.w_radps; }},
    {"saturated", "1", "1 when a controller limit acted",
     [](R r) { return r.control.saturated ? 1.0 : 0.0; }},
    {"x_odom_m", "m", "encoders + gyro dead reckoning", [](R r) { return r.odometry_pose.x_m; }},
    {"y_odom_m", "m", "", [](R r) { return r.odometry_pose.y_m; }},
    {"theta_odom_rad", "rad", "", [](R r) { return r.odometry_pose.theta_rad; }},
    {"tauR_nm", "N m", "motor torque at each wheel (simulators only)",
     [](R r) { return r.telemetry.motor_torque_nm[0]; }},
    {"tauL_nm", "N m", "", [](R r) { return r.telemetry.motor_torque_nm[1]; }},
    {"slipR", "1", "slip ratio (omega R - v_x) / max(|omega R|, |v_x|)",
     [](R r) { return r.telemetry.slip_ratio[0]; }},
    {"slipL", "1", "", [](R r) { return r.telemetry.slip_ratio[1]; }},
    {"lat_slipR_mps", "m/s", "wheel-centre velocity along the axle",
     [](R r) { return r.telemetry.lateral_slip_mps[0]; }},
    {"lat_slipL_mps", "m/s", "", [](R r) { return r.telemetry.lateral_slip_mps[1]; }},
    {"Lh_e_fb_m", "m", "the formation errors as the controller saw them",
     [](R r) { return r.control.error.e(0); }},
    {"phi_e_fb_rad", "rad", "", [](R r) { return r.control.error.e(1); }},
    {"active_disturbances", "", "indices of the disturbances acting, joined by +", nullptr},
};

}  // namespace

std::span<const LogColumn> LogColumns() { return kColumns; }

std::string LogCsvHeader() {
  std::string header;
  for (const LogColumn& c : kColumns) header.append(header.empty() ? "" : ",").append(c.name);
  return header;
}

// The cells' format strings are compiled (FMT_COMPILE): a cell costs its shortest round-trip
// digits alone, not a parse of "{}," as well; the bytes are the same.
std::string FormatLogCsv(const RunResult& result) {
  fmt::memory_buffer out;
  const auto to = std::back_inserter(out);
  fmt::format_to(to, FMT_COMPILE("{}\n"), LogCsvHeader());
  for (const LogRow& r : result.rows) {
    for (const LogColumn& c : kColumns) {
      if (c.get != nullptr) fmt::format_to(to, FMT_COMPILE("{},"), c.get(r));
    }
    for (std::size_t i = 0; i < r.active.size(); ++i) {
      if (i > 0) out.push_back('+');
      fmt::format_to(to, FMT_COMPILE("{}"), r.active[i]);
    }
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

std::string FormatMetricsJson(const Scenario& scenario, const RunResult& result) {
  const RunMetrics& m = result.metrics;
  nlohmann::ordered_json j;
  j["scenario"] = scenario.name;
  j["controller"] = scenario.controller.type;
  j["status"] = RunStatusName(result.status);
  j["reason"] = result.reason;
  j["warnings"] = result.warnings;
  j["seed"] = scenario.seed;
  j["period_s"] = scenario.controller.period_s;
  j["physics_rate_hz"] = scenario.physics_rate_hz;
  j["duration_s"] = Number(m.duration_s);
  j["periods"] = m.periods;
  j["transient_s"] = scenario.metrics.transient_s;
  // every metric under its one name (controller/metrics.cpp, MetricTable)
  nlohmann::ordered_json metrics, seen;
  for (const MetricInfo& info : MetricTable()) {
    metrics[info.name] = Number(info.get(m));
    // the errors as the controller saw them through its feedback (odometry on bullet)
    if (info.of_errors) seen[info.name] = Number(info.get(result.feedback_metrics));
  }
  j["metrics"] = metrics;
  j["feedback_view"] = seen;
  // every disturbance of the scenario, with the periods in which it acted
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const DisturbanceSpec& d : scenario.disturbances) {
    int periods = 0;
    for (const LogRow& row : result.rows) {
      periods += std::find(row.active.begin(), row.active.end(), d.index) != row.active.end();
    }
    list.push_back({{"index", d.index},
                    {"type", DisturbanceTypeName(d.type)},
                    {"start_s", d.start_s},
                    {"end_s", Number(d.end_s())},
                    {"zero_magnitude", IsNoOp(d)},
                    {"active_periods", periods}});
  }
  j["disturbances"] = list;
  return j.dump(2) + "\n";
}

const std::vector<std::string>& RunFolderEntries() {
  static const std::vector<std::string> names = {"scenario.yaml", "log.csv", "metrics.json",
                                                 "snapshots",     "plots",   "report.html",
                                                 kFolderKindFile};
  return names;
}

std::string WriteRunFiles(const std::filesystem::path& staged, const Scenario& scenario,
                          const std::string& effective_yaml, const RunResult& result) {
  const NamedContent files[] = {{"scenario.yaml", effective_yaml},
                                {"log.csv", FormatLogCsv(result)},
                                {"metrics.json", FormatMetricsJson(scenario, result)},
                                {kFolderKindFile, "run\n"}};
  for (const auto& [name, content] : files) {
    if (std::string err = WriteFileAtomically(staged / name, content); !err.empty()) return err;
  }
  return {};
}

std::string WriteRunOutputs(const std::filesystem::path& dir, const Scenario& scenario,
                            const std::string& effective_yaml, const RunResult& result) {
  StagedFolder staged;
  std::string err = staged.Open(dir, RunFolderEntries());
  if (err.empty()) err = WriteRunFiles(staged.path(), scenario, effective_yaml, result);
  return err.empty() ? staged.Commit() : err;
}

}  // namespace twistbench
