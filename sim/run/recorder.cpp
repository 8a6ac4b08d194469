#include "sim/run/recorder.hpp"

#include <cmath>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sim/run/atomic_file.hpp"

namespace twistbench {

namespace {

// NaN and inf are not JSON: null
nlohmann::ordered_json Number(double x) {
  if (!std::isfinite(x)) return nullptr;
  return x;
}

nlohmann::ordered_json ChannelJson(const ChannelMetrics& c) {
  nlohmann::ordered_json j;
  j["rms"] = Number(c.rms);
  j["iae"] = Number(c.iae);
  j["max_abs"] = Number(c.max_abs);
  j["reaching_time_s"] = Number(c.reaching_time_s);
  j["settling_time_s"] = Number(c.settling_time_s);
  j["s_sign_changes_per_s"] = Number(c.s_sign_changes_per_s);
  return j;
}

}  // namespace

std::string LogCsvHeader() {
  return "t_s,x_m,y_m,theta_rad,xd_m,yd_m,thetad_rad,vd_mps,wd_radps,"
         "x_fb_m,y_fb_m,theta_fb_rad,Lh_m,phi_rad,Lh_e_m,phi_e_rad,"
         "s1,s2,sigma1,sigma2,u1_1,u1_2,v_raw_mps,w_raw_radps,"
         "v_cmd_mps,w_cmd_radps,wR_cmd_radps,wL_cmd_radps,v_robot_mps,w_robot_radps,saturated,"
         "x_odom_m,y_odom_m,theta_odom_rad,tauR_nm,tauL_nm,slipR,slipL,lat_slipR_mps,"
         "lat_slipL_mps,Lh_e_fb_m,phi_e_fb_rad,active_disturbances";
}

std::string FormatLogCsv(const RunResult& result) {
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", LogCsvHeader());
  for (const LogRow& r : result.rows) {
    const ControlOutput& c = r.control;
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},", r.t_s, r.true_pose.x_m,
                   r.true_pose.y_m, r.true_pose.theta_rad, r.reference.pose.x_m,
                   r.reference.pose.y_m, r.reference.pose.theta_rad, r.reference.v_mps,
                   r.reference.w_radps);
    const TrackingError& e = r.true_error;
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},", r.feedback_pose.x_m,
                   r.feedback_pose.y_m, r.feedback_pose.theta_rad, e.Lh_m, e.phi_rad, e.e(0),
                   e.e(1));
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},", c.s[0], c.s[1],
                   c.sigma[0], c.sigma[1], c.u1[0], c.u1[1], c.command_unsaturated.v_mps,
                   c.command_unsaturated.w_radps);
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},", c.command.v_mps,
                   c.command.w_radps, c.wheels.right_radps, c.wheels.left_radps,
                   r.robot_twist.v_mps, r.robot_twist.w_radps, c.saturated ? 1 : 0);
    const PlantTelemetry& p = r.telemetry;
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},", r.odometry_pose.x_m,
                   r.odometry_pose.y_m, r.odometry_pose.theta_rad, p.motor_torque_nm[0],
                   p.motor_torque_nm[1], p.slip_ratio[0], p.slip_ratio[1], p.lateral_slip_mps[0],
                   p.lateral_slip_mps[1]);
    fmt::format_to(std::back_inserter(out), "{},{},{}\n", c.error.e(0), c.error.e(1), r.active);
  }
  return fmt::to_string(out);
}

std::string FormatMetricsJson(const Scenario& scenario, const RunResult& result) {
  const RunMetrics& m = result.metrics;
  nlohmann::ordered_json j;
  j["scenario"] = scenario.name;
  j["controller"] = ControllerTypeName(scenario.controller.type);
  j["status"] = RunStatusName(result.status);
  j["reason"] = result.reason;
  j["seed"] = scenario.seed;
  j["period_s"] = scenario.controller.period_s;
  j["physics_rate_hz"] = scenario.physics_rate_hz;
  j["duration_s"] = Number(m.duration_s);
  j["periods"] = m.periods;
  j["transient_s"] = scenario.metrics.transient_s;
  j["Lh_e_m"] = ChannelJson(m.channel[0]);
  j["phi_e_rad"] = ChannelJson(m.channel[1]);
  // the errors as the controller saw them through its feedback (odometry on bullet)
  j["feedback_view"] = {{"Lh_e_m", ChannelJson(result.feedback_metrics.channel[0])},
                        {"phi_e_rad", ChannelJson(result.feedback_metrics.channel[1])}};
  j["chattering"] = {{"tv_v_cmd_mps_per_s", Number(m.tv_v_mps_per_s)},
                     {"tv_w_cmd_radps_per_s", Number(m.tv_w_radps_per_s)},
                     {"s1_sign_changes_per_s", Number(m.channel[0].s_sign_changes_per_s)},
                     {"s2_sign_changes_per_s", Number(m.channel[1].s_sign_changes_per_s)}};
  j["effort"] = {{"rms_v_cmd_mps", Number(m.effort_v)}, {"rms_w_cmd_radps", Number(m.effort_w)}};
  j["peak_v_cmd_mps"] = Number(m.peak_v_mps);
  j["peak_w_cmd_radps"] = Number(m.peak_w_radps);
  j["saturated_fraction"] = Number(m.saturated_fraction);
  // every disturbance of the scenario, with the periods in which it acted
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const DisturbanceSpec& d : scenario.disturbances) {
    int periods = 0;
    const std::string me = std::to_string(d.index);
    for (const LogRow& row : result.rows) {
      std::size_t from = 0;
      while (from <= row.active.size()) {
        const std::size_t to = std::min(row.active.find('+', from), row.active.size());
        if (row.active.compare(from, to - from, me) == 0 && to > from) {
          ++periods;
          break;
        }
        from = to + 1;
      }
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

std::string WriteRunOutputs(const std::filesystem::path& dir, const Scenario& scenario,
                            const std::string& effective_yaml, const RunResult& result) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "cannot create " + dir.string() + ": " + ec.message();
  // the log first, metrics last: a metrics.json always has its log beside it
  if (std::string err = WriteFileAtomically(dir / "scenario.yaml", effective_yaml); !err.empty())
    return err;
  if (std::string err = WriteFileAtomically(dir / "log.csv", FormatLogCsv(result)); !err.empty())
    return err;
  return WriteFileAtomically(dir / "metrics.json", FormatMetricsJson(scenario, result));
}

}  // namespace twistbench
