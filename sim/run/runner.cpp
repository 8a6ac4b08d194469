#include "sim/run/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "controller/odometry.hpp"
#include "sim/disturbances/disturbance_kind.hpp"

namespace twistbench {

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kLost:
      return "lost";
  }
  return "?";
}

std::string LostDetector::Check(double t_s, double lh_e_m) {
  if (!(std::abs(lh_e_m) > threshold_m_)) {
    above_since_s_ = NAN;
    return {};
  }
  if (std::isnan(above_since_s_)) above_since_s_ = t_s;
  if (t_s - above_since_s_ < limits_.lost_after_s - 1e-9) return {};
  const std::string which =
      threshold_m_ < limits_.lost_Lh_e_m
          ? fmt::format("limits.lost_Lh_d_ratio x Lh_d = {:g} m", threshold_m_)
          : fmt::format("limits.lost_Lh_e_m = {:g} m", limits_.lost_Lh_e_m);
  return fmt::format("|Lh_e| stayed above {} for {:g} s (from t = {:.6g} s to t = {:.6g} s)", which,
                     limits_.lost_after_s, above_since_s_, t_s);
}

std::vector<std::string> RunWarnings(const Scenario& scenario, const std::vector<LogRow>& rows) {
  std::vector<std::string> warnings;
  if (rows.empty()) return warnings;
  const RunLimits& limits = scenario.limits;
  const FirmwareLimits& caps = scenario.robot.firmware.limits;
  const double v_cap = limits.windup_ratio * caps.trans_vel_max_mps;
  const double w_cap = limits.windup_ratio * caps.rot_vel_max_radps;
  int beyond = 0;
  double peak_v = 0.0, peak_w = 0.0;
  for (const LogRow& row : rows) {
    const double v = std::abs(row.control.command.v_mps), w = std::abs(row.control.command.w_radps);
    beyond += v > v_cap || w > w_cap ? 1 : 0;
    peak_v = std::max(peak_v, v);
    peak_w = std::max(peak_w, w);
  }
  const double share = static_cast<double>(beyond) / static_cast<double>(rows.size());
  if (beyond > 0 && share > limits.windup_share) {
    warnings.push_back(fmt::format(
        "wound_up: the command was beyond limits.windup_ratio = {:g} times the firmware's caps "
        "({:g} m/s, {:g} rad/s) in {:.1f} % of the periods (limits.windup_share = {:g} %); peaks "
        "|v_cmd| {:.3g} m/s, |w_cmd| {:.3g} rad/s",
        limits.windup_ratio, caps.trans_vel_max_mps, caps.rot_vel_max_radps, 100.0 * share,
        100.0 * limits.windup_share, peak_v, peak_w));
  }
  return warnings;
}

namespace {

bool Finite(const ControlOutput& c) {
  return std::isfinite(c.command.v_mps) && std::isfinite(c.command.w_radps) &&
         std::isfinite(c.s[0]) && std::isfinite(c.s[1]) && std::isfinite(c.error.e(0)) &&
         std::isfinite(c.error.e(1));
}

PeriodRecord ToRecord(const LogRow& row) {
  PeriodRecord r;
  r.t_s = row.t_s;
  r.e = {row.true_error.e(0), row.true_error.e(1)};
  r.s = row.control.s;
  r.command = row.control.command;
  r.saturated = row.control.saturated;
  return r;
}

// the disturbances acting in the period starting at t: in their window (an impulse: fired in
// it; terrain: always) and not of zero magnitude
std::vector<int> ActiveDisturbances(const std::vector<DisturbanceSpec>& specs, double t,
                                    double period) {
  std::vector<int> out;
  for (const DisturbanceSpec& d : specs) {
    if (IsNoOp(d)) continue;
    const DisturbanceKind& kind = KindOf(d.type);
    const bool on = kind.active != nullptr ? kind.active(d, t, period)
                                           : kind.window == WindowKeys::kTerrain || d.InWindow(t);
    if (on) out.push_back(d.index);
  }
  return out;
}

}  // namespace

RunResult RunClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
                        SimulatedPlant& plant) {
  return RunClosedLoop(scenario, reference, robot, &plant);
}

RunResult RunClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
                        SimulatedPlant* plant) {
  RunResult result;
  const double period_s = scenario.controller.period_s;
  const double dt_s = 1.0 / scenario.physics_rate_hz;
  const auto steps_per_period = static_cast<int>(std::llround(period_s * scenario.physics_rate_hz));
  // periods at t_k = k Ts for every t_k <= duration (times from k, never accumulated)
  // a run keeps every period in memory: beyond kMaxRunPeriods (about 600 MB of rows) it is
  // refused, as the loader refuses it (a Scenario built in code is held to the same bound)
  const double periods = std::floor(scenario.duration_s / period_s + 1e-9);
  if (!(periods <= kMaxRunPeriods)) {
    result.status = RunStatus::kFailed;
    result.reason = fmt::format(
        "duration_s / controller.period_s = {} periods, more than the {} a "
        "run may keep",
        periods, kMaxRunPeriods);
    return result;
  }
  const auto last_period = static_cast<long>(periods);
  result.rows.reserve(static_cast<std::size_t>(last_period + 1));

  TrackingController controller(scenario.controller, scenario.formation,
                                scenario.robot.model.geometry);
  // what is measured: the true pose's errors, with the true offset d of the controlled point
  const double true_d_m = scenario.parameter_errors.d
                              ? scenario.parameter_errors.d->Apply(scenario.controller.d_m)
                              : scenario.controller.d_m;
  ErrorModel truth(scenario.formation, true_d_m);
  // the odometry starts from the known initial pose, as ARIA's does
  OdometryConfig odometry_config;
  odometry_config.geometry = scenario.robot.model.geometry;
  odometry_config.ticks_per_wheel_rev = 1.0;  // set from the first reading
  odometry_config.gyro_weight = scenario.odometry_gyro_weight;
  std::optional<Odometry> odometry;
  // without a plant (a real robot) the robot's reported pose stands in for the ground truth
  const FeedbackSource feedback = scenario.feedback != FeedbackSource::kDefault ? scenario.feedback
                                  : plant == nullptr ? FeedbackSource::kGroundTruth
                                  : IsPhysicsEngine(scenario.robot.backend)
                                      ? FeedbackSource::kOdometry
                                      : FeedbackSource::kGroundTruth;
  // open loop (controller.feedback: none): no controller, no formation to lose
  const bool open_loop = feedback == FeedbackSource::kNone;
  LostDetector lost(scenario.limits, scenario.formation.Lh_d_m);
  auto fail = [&](RunStatus status, std::string why) {
    result.status = status;
    result.reason = std::move(why);
  };

  // lifecycle: configure, activate
  if (HalStatus st = robot.Configure(); !st.ok) {
    fail(RunStatus::kFailed, "robot configure: " + st.message);
    return result;
  }
  if (HalStatus st = robot.Activate(); !st.ok) {
    fail(RunStatus::kFailed, "robot activate: " + st.message);
    return result;
  }

  const auto wall0 = std::chrono::steady_clock::now();
  // a real robot keeps its own time: the periods are paced to the wall clock, times its speed
  const double pace = robot.WallClockSpeed();
  for (long k = 0; k <= last_period; ++k) {
    const double t_s = static_cast<double>(k) * period_s;
    if (pace > 0.0) {
      std::this_thread::sleep_until(wall0 +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                        std::chrono::duration<double>(t_s / pace)));
    }
    // read -> feedback -> controller -> write, through the HAL only
    SensorState sensors;
    if (HalStatus st = robot.Read(t_s, sensors); !st.ok) {
      fail(RunStatus::kFailed, "robot read: " + st.message);
      break;
    }
    LogRow row;
    row.t_s = t_s;
    if (plant != nullptr) {
      row.true_pose = plant->GroundTruthPose();
      row.robot_twist = plant->GroundTruthTwist();
      row.telemetry = plant->Telemetry();
    } else {
      row.true_pose = sensors.reported_pose;
      row.robot_twist = TwistFromWheelSpeeds(sensors.wheel_speeds, scenario.robot.model.geometry);
    }
    if (!odometry && sensors.ticks_per_wheel_rev > 0.0) {
      odometry_config.ticks_per_wheel_rev = sensors.ticks_per_wheel_rev;
      odometry.emplace(odometry_config, scenario.robot.initial_pose);
    }
    if (odometry) {
      odometry->Update(sensors.encoder_ticks, sensors.gyro_angle_rad);
      row.odometry_pose = odometry->pose();
    }
    if (feedback == FeedbackSource::kOdometry && !odometry) {
      fail(RunStatus::kFailed, "controller.feedback is odometry but the robot has no encoders");
      break;
    }
    row.feedback_pose = feedback == FeedbackSource::kOdometry ? row.odometry_pose : row.true_pose;
    row.reference = reference.Sample(t_s);
    row.true_error = truth.Evaluate(row.true_pose, row.reference);
    if (open_loop) {
      // the reference's own velocity is the command: an excitation, for identification
      row.control.error = row.true_error;
      row.control.command = {row.reference.v_mps, row.reference.w_radps};
      row.control.command_unsaturated = row.control.command;
      row.control.wheels = WheelSpeedsFromTwist(row.control.command, scenario.robot.model.geometry);
    } else {
      row.control = controller.Update(row.feedback_pose, row.reference);
    }
    row.active = ActiveDisturbances(scenario.disturbances, t_s, period_s);
    const bool finite = Finite(row.control) && row.true_error.e.allFinite();
    const double lh_e = row.true_error.e(0);
    result.rows.push_back(row);
    if (!finite) {
      fail(RunStatus::kFailed, "non-finite error or command at t = " + std::to_string(t_s) + " s");
      break;
    }
    if (!open_loop && std::abs(lh_e) > scenario.divergence_Lh_e_m) {
      fail(RunStatus::kDiverged,
           "|Lh_e| exceeded divergence_Lh_e_m at t = " + std::to_string(t_s) + " s");
      break;
    }
    if (std::string why = open_loop ? std::string() : lost.Check(t_s, lh_e); !why.empty()) {
      fail(RunStatus::kLost, std::move(why));
      break;
    }
    if (HalStatus st = robot.Write(t_s, row.control.wheels); !st.ok) {
      fail(RunStatus::kFailed, "robot write: " + st.message);
      break;
    }
    if (k == last_period || plant == nullptr) continue;
    // zero-order hold over the period
    for (int j = 0; j < steps_per_period; ++j) plant->Step(dt_s);
  }
  robot.Deactivate();

  std::vector<PeriodRecord> records;
  records.reserve(result.rows.size());
  for (const LogRow& row : result.rows) records.push_back(ToRecord(row));
  result.metrics = ComputeMetrics(records, scenario.metrics, period_s);
  for (std::size_t k = 0; k < records.size(); ++k) {
    records[k].e = {result.rows[k].control.error.e(0), result.rows[k].control.error.e(1)};
  }
  result.feedback_metrics = ComputeMetrics(records, scenario.metrics, period_s);
  result.warnings = RunWarnings(scenario, result.rows);
  return result;
}

RunResult RunScenario(const Scenario& scenario) {
  const std::unique_ptr<Reference> reference = MakeReference(scenario.reference);
  Backend backend = MakeBackend(scenario);
  return RunClosedLoop(scenario, *reference, *backend.robot, backend.plant);
}

namespace {

bool SamePoints(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return p == q; });
}

}  // namespace

std::shared_ptr<const Reference> ReferenceCache::Get(const ReferenceSpec& spec) {
  if (spec.type != ReferenceType::kWaypoints) return MakeReference(spec);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const Entry& e : entries_) {
      if (e.limits == spec.limits && SamePoints(e.waypoints_m, spec.waypoints_m)) {
        return e.reference;
      }
    }
  }
  // planned outside the lock: two runs that miss together plan the same path twice, and one
  // plan is kept
  std::shared_ptr<const Reference> made = MakeReference(spec);
  const std::lock_guard<std::mutex> lock(mutex_);
  ++built_;
  for (const Entry& e : entries_) {
    if (e.limits == spec.limits && SamePoints(e.waypoints_m, spec.waypoints_m)) return e.reference;
  }
  if (capacity_ == 0) return made;
  if (entries_.size() >= capacity_) entries_.pop_front();
  entries_.push_back({spec.waypoints_m, spec.limits, made});
  return made;
}

std::size_t ReferenceCache::plans_built() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return built_;
}

RunResult RunScenario(const Scenario& scenario, ReferenceCache& references) {
  const std::shared_ptr<const Reference> reference = references.Get(scenario.reference);
  Backend backend = MakeBackend(scenario);
  return RunClosedLoop(scenario, *reference, *backend.robot, backend.plant);
}

}  // namespace twistbench
