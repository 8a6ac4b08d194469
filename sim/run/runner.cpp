#include "sim/run/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include <fmt/format.h>

#include "controller/odometry.hpp"
#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/laws/external_law.hpp"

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

// the pose the controller is given: the scenario's, or by default ground truth without a plant
// (a real robot) and on the kinematic robot, odometry on an engine
FeedbackSource FeedbackOf(const Scenario& scenario, const SimulatedPlant* plant) {
  return scenario.feedback != FeedbackSource::kDefault ? scenario.feedback
         : plant == nullptr                            ? FeedbackSource::kGroundTruth
         : IsPhysicsEngine(scenario.robot.backend)     ? FeedbackSource::kOdometry
                                                       : FeedbackSource::kGroundTruth;
}

// the odometry's config: the robot's geometry, its ticks from the first reading
OdometryConfig OdometryConfigOf(const Scenario& scenario) {
  OdometryConfig config;
  config.geometry = scenario.robot.model.geometry;
  config.ticks_per_wheel_rev = 1.0;  // set from the first reading
  config.gyro_weight = scenario.odometry_gyro_weight;
  return config;
}

}  // namespace

ClosedLoop::ClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
                       SimulatedPlant* plant, std::unique_ptr<ControlLaw> law)
    : scenario_(scenario),
      reference_(reference),
      robot_(robot),
      plant_(plant),
      period_s_(scenario.controller.period_s),
      dt_s_(1.0 / scenario.physics_rate_hz),
      steps_per_period_(static_cast<int>(std::llround(period_s_ * scenario.physics_rate_hz))),
      // what is measured: the true pose's errors, with the true offset d of the controlled point
      truth_(scenario.formation, scenario.parameter_errors.d
                                     ? scenario.parameter_errors.d->Apply(scenario.controller.d_m)
                                     : scenario.controller.d_m),
      odometry_config_(OdometryConfigOf(scenario)),
      feedback_(FeedbackOf(scenario, plant)),
      // open loop (controller.feedback: none): no controller, no formation to lose
      open_loop_(feedback_ == FeedbackSource::kNone),
      lost_(scenario.limits, scenario.formation.Lh_d_m) {
  // periods at t_k = k Ts for every t_k <= duration (times from k, never accumulated)
  // a run keeps every period in memory: beyond kMaxRunPeriods (about 600 MB of rows) it is
  // refused, as the loader refuses it (a Scenario built in code is held to the same bound)
  const double periods = std::floor(scenario.duration_s / period_s_ + 1e-9);
  if (!(periods <= kMaxRunPeriods)) {
    Fail(RunStatus::kFailed,
         fmt::format("duration_s / controller.period_s = {} periods, more than the {} a "
                     "run may keep",
                     periods, kMaxRunPeriods));
    return;
  }
  last_period_ = static_cast<long>(periods);
  result_.rows.reserve(static_cast<std::size_t>(last_period_ + 1));
  // the law: a built-in one (the controller makes it), `law`, or one from outside (a Python
  // process, a plugin) made here, whose failure to start fails the run (open loop runs none)
  try {
    if (open_loop_) {
      law = std::make_unique<ControlLaw>();
    } else if (law == nullptr) {
      law = MakeExternalLaw(scenario);
    }
  } catch (const ControlLawError& e) {
    Fail(RunStatus::kFailed, e.what());
    return;
  } catch (const std::exception& e) {  // out of memory, a system error: the run's, not ours
    Fail(RunStatus::kFailed, fmt::format("controller: {}", e.what()));
    return;
  }
  controller_.emplace(scenario.controller, scenario.formation, scenario.robot.model.geometry,
                      std::move(law));
}

ClosedLoop::~ClosedLoop() {
  if (activated_) robot_.Deactivate();
}

void ClosedLoop::Fail(RunStatus status, std::string why) {
  result_.status = status;
  result_.reason = std::move(why);
  ended_ = true;
}

bool ClosedLoop::Start() {
  if (ended_) return false;
  // lifecycle: configure, activate
  if (HalStatus st = robot_.Configure(); !st.ok) {
    Fail(RunStatus::kFailed, "robot configure: " + st.message);
    return false;
  }
  if (HalStatus st = robot_.Activate(); !st.ok) {
    Fail(RunStatus::kFailed, "robot activate: " + st.message);
    return false;
  }
  activated_ = true;
  wall0_ = std::chrono::steady_clock::now();
  // a real robot keeps its own time: the periods are paced to the wall clock, times its speed
  pace_ = robot_.WallClockSpeed();
  return true;
}

bool ClosedLoop::Observe() {
  if (ended_) return false;
  const double t_s = static_cast<double>(k_) * period_s_;
  if (pace_ > 0.0) {
    std::this_thread::sleep_until(wall0_ +
                                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(t_s / pace_)));
  }
  // read -> feedback -> controller -> write, through the HAL only
  sensors_ = SensorState{};
  if (HalStatus st = robot_.Read(t_s, sensors_); !st.ok) {
    Fail(RunStatus::kFailed, "robot read: " + st.message);
    return false;
  }
  LogRow& row = row_;
  row = LogRow{};
  row.t_s = t_s;
  if (plant_ != nullptr) {
    row.true_pose = plant_->GroundTruthPose();
    row.robot_twist = plant_->GroundTruthTwist();
    row.telemetry = plant_->Telemetry();
  } else {
    row.true_pose = sensors_.reported_pose;
    row.robot_twist = TwistFromWheelSpeeds(sensors_.wheel_speeds, scenario_.robot.model.geometry);
  }
  // the odometry starts from the known initial pose, as ARIA's does
  if (!odometry_ && sensors_.ticks_per_wheel_rev > 0.0) {
    odometry_config_.ticks_per_wheel_rev = sensors_.ticks_per_wheel_rev;
    odometry_.emplace(odometry_config_, scenario_.robot.initial_pose);
  }
  if (odometry_) {
    odometry_->Update(sensors_.encoder_ticks, sensors_.gyro_angle_rad);
    row.odometry_pose = odometry_->pose();
  }
  if (feedback_ == FeedbackSource::kOdometry && !odometry_) {
    Fail(RunStatus::kFailed, "controller.feedback is odometry but the robot has no encoders");
    return false;
  }
  row.feedback_pose = feedback_ == FeedbackSource::kOdometry ? row.odometry_pose : row.true_pose;
  row.reference = reference_.Sample(t_s);
  row.true_error = truth_.Evaluate(row.true_pose, row.reference);
  return true;
}

bool ClosedLoop::Act() {
  if (ended_) return false;
  LogRow& row = row_;
  const double t_s = row.t_s;
  if (open_loop_) {
    // the reference's own velocity is the command: an excitation, for identification
    row.control.error = row.true_error;
    row.control.command = {row.reference.v_mps, row.reference.w_radps};
    row.control.command_unsaturated = row.control.command;
    row.control.wheels = WheelSpeedsFromTwist(row.control.command, scenario_.robot.model.geometry);
  } else {
    try {
      row.control = controller_->Update(row.feedback_pose, row.reference);
    } catch (const ControlLawError& e) {
      Fail(RunStatus::kFailed, fmt::format("{} (at t = {} s)", e.what(), t_s));
      return false;
    } catch (const std::exception& e) {
      Fail(RunStatus::kFailed, fmt::format("controller: {} (at t = {} s)", e.what(), t_s));
      return false;
    }
  }
  row.active = ActiveDisturbances(scenario_.disturbances, t_s, period_s_);
  const bool finite = Finite(row.control) && row.true_error.e.allFinite();
  const double lh_e = row.true_error.e(0);
  result_.rows.push_back(row);
  if (!finite) {
    Fail(RunStatus::kFailed, "non-finite error or command at t = " + std::to_string(t_s) + " s");
    return false;
  }
  if (!open_loop_ && std::abs(lh_e) > scenario_.divergence_Lh_e_m) {
    Fail(RunStatus::kDiverged,
         "|Lh_e| exceeded divergence_Lh_e_m at t = " + std::to_string(t_s) + " s");
    return false;
  }
  if (std::string why = open_loop_ ? std::string() : lost_.Check(t_s, lh_e); !why.empty()) {
    Fail(RunStatus::kLost, std::move(why));
    return false;
  }
  if (HalStatus st = robot_.Write(t_s, row.control.wheels); !st.ok) {
    Fail(RunStatus::kFailed, "robot write: " + st.message);
    return false;
  }
  if (k_ == last_period_) {
    ended_ = true;  // the whole run: its status stays ok
    return false;
  }
  ++k_;
  if (plant_ == nullptr) return true;
  // zero-order hold over the period
  for (int j = 0; j < steps_per_period_; ++j) plant_->Step(dt_s_);
  return true;
}

RunResult ClosedLoop::Finish() {
  ended_ = true;
  // a run that never started (its law, its robot's configure or activate failed) has no metrics
  if (!activated_) return std::move(result_);
  robot_.Deactivate();
  activated_ = false;
  std::vector<PeriodRecord> records;
  records.reserve(result_.rows.size());
  for (const LogRow& row : result_.rows) records.push_back(ToRecord(row));
  result_.metrics = ComputeMetrics(records, scenario_.metrics, period_s_);
  for (std::size_t k = 0; k < records.size(); ++k) {
    records[k].e = {result_.rows[k].control.error.e(0), result_.rows[k].control.error.e(1)};
  }
  result_.feedback_metrics = ComputeMetrics(records, scenario_.metrics, period_s_);
  result_.warnings = RunWarnings(scenario_, result_.rows);
  return std::move(result_);
}

RunResult RunClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
                        SimulatedPlant& plant) {
  return RunClosedLoop(scenario, reference, robot, &plant);
}

RunResult RunClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
                        SimulatedPlant* plant) {
  ClosedLoop loop(scenario, reference, robot, plant);
  if (loop.Start()) {
    while (loop.Observe() && loop.Act()) {
    }
  }
  return loop.Finish();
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
