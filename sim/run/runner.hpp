#pragma once
/// The closed loop: the plant steps at physics_rate_hz, the controller runs every period_s
/// with a zero-order hold, and the two meet only through the HAL.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "controller/metrics.hpp"
#include "controller/odometry.hpp"
#include "controller/reference.hpp"
#include "controller/tracking_controller.hpp"
#include "sim/firmware/firmware_robot.hpp"
#include "sim/hal/robot_hardware.hpp"
#include "sim/run/disturbed_robot.hpp"
#include "sim/scenario/scenario.hpp"

namespace twistbench {

/// One control period as recorded: the state and errors at t_k and the command computed
/// from them.
struct LogRow {
  double t_s = 0.0;
  Pose2 true_pose;           ///< ground truth at t_k (recorder only)
  Pose2 feedback_pose;       ///< the pose the controller was given
  Pose2 odometry_pose;       ///< encoders + gyro dead reckoning at t_k
  TrackingError true_error;  ///< the errors of the true pose (with the true d): what is measured
  std::vector<int> active;   ///< indices of the disturbances acting at t_k, in scenario order
  PlantTelemetry telemetry;  ///< torques and slip at t_k (recorder only)
  ReferenceSample reference;
  ControlOutput control;
  Twist2 robot_twist;  ///< true body velocity at t_k (before this period's command)
};

/// How a run ended.
enum class RunStatus {
  kOk,
  kFailed,    ///< a NaN, a HAL error, a run too long to keep
  kDiverged,  ///< |Lh_e| beyond divergence_Lh_e_m
  kLost,      ///< |Lh_e| above limits.lost_Lh_e_m for limits.lost_after_s
};

/// "ok", "failed", "diverged", "lost".
const char* RunStatusName(RunStatus status);

/// Watches the true |Lh_e| period by period for `limits:` (the runner, `twistbench serve`).
class LostDetector {
 public:
  /// `formation_Lh_m`: the formation's Lh_d, which lost_Lh_d_ratio scales (a formation of
  /// Lh_d = 0, the controlled point on the robot, has the absolute threshold only).
  LostDetector(const RunLimits& limits, double formation_Lh_m)
      : limits_(limits),
        threshold_m_(formation_Lh_m > 0.0
                         ? std::min(limits.lost_Lh_e_m, limits.lost_Lh_d_ratio * formation_Lh_m)
                         : limits.lost_Lh_e_m) {}
  /// The reason when the robot counts as lost at t_s with this |Lh_e| (from then on), else "".
  std::string Check(double t_s, double lh_e_m);

 private:
  RunLimits limits_;
  double threshold_m_;          // the lower of the absolute and the formation's threshold
  double above_since_s_ = NAN;  // start of the current stretch above the threshold
};

/// What a run that may have ended ok still hides, a line each ("wound_up: ..."): commands
/// beyond limits.windup_ratio times the firmware's caps in more than limits.windup_share of the
/// periods. Empty when nothing is.
std::vector<std::string> RunWarnings(const Scenario& scenario, const std::vector<LogRow>& rows);

struct RunResult {
  RunStatus status = RunStatus::kOk;
  std::string reason;                 ///< why, when not ok
  std::vector<std::string> warnings;  ///< RunWarnings: what an ok status does not say
  std::vector<LogRow> rows;           ///< every period that was computed
  RunMetrics metrics;                 ///< from the true errors (what is measured)
  RunMetrics feedback_metrics;  ///< the same from the errors the controller saw (its feedback)
};

/// The closed loop one period at a time: RunClosedLoop runs it to the end; a step API (the
/// Python module's Env) drives it with a law whose command comes from outside. Each period is
/// Observe (read the robot at t_k, the feedback, the reference, the true errors) then Act (the
/// law, the checks, the write, the plant stepped over the period). The row of a period is
/// recorded by its Act.
class ClosedLoop {
 public:
  /// `law`: the law to run instead of the scenario's (nullptr: the scenario's). A law from
  /// outside that cannot be made ends the run at once (failed).
  ClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
             SimulatedPlant* plant, std::unique_ptr<ControlLaw> law = nullptr);
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;
  /// An abandoned loop (a step API's episode not run to its end) deactivates its robot.
  ~ClosedLoop();

  /// Configures and activates the robot; false when the run has ended.
  bool Start();
  /// Reads period k's sensors and fills its row up to the controller; false when the run ended.
  bool Observe();
  /// The period's command, its checks and its write, then the plant to t_{k+1}; false when the
  /// run ended, by a status or after its last period.
  bool Act();
  /// Deactivates the robot and computes the metrics: the run's result (once).
  RunResult Finish();

  bool ended() const { return ended_; }
  /// The status and reason so far (ok until something ends the run).
  RunStatus status() const { return result_.status; }
  const std::string& reason() const { return result_.reason; }
  /// The period being run: its sensors and (after Observe) its row.
  long period() const { return k_; }
  long last_period() const { return last_period_; }
  const SensorState& sensors() const { return sensors_; }
  const LogRow& row() const { return row_; }

 private:
  void Fail(RunStatus status, std::string why);

  const Scenario& scenario_;
  const Reference& reference_;
  RobotHardware& robot_;
  SimulatedPlant* plant_;
  double period_s_, dt_s_;
  int steps_per_period_;
  ErrorModel truth_;
  OdometryConfig odometry_config_;
  std::optional<Odometry> odometry_;
  FeedbackSource feedback_;
  bool open_loop_;
  LostDetector lost_;
  std::optional<TrackingController> controller_;
  RunResult result_;
  long k_ = 0, last_period_ = 0;
  bool ended_ = false, activated_ = false;
  double pace_ = 0.0;
  std::chrono::steady_clock::time_point wall0_;
  SensorState sensors_;
  LogRow row_;
};

/// Runs the closed loop over `robot` (which must also be `plant`, or the plant behind it).
/// Does not throw; a NaN, a HAL error or divergence ends the run with that status.
RunResult RunClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
                        SimulatedPlant& plant);

/// The same; with plant == nullptr (a real robot, the arcos backend) the periods are paced to
/// the wall clock instead of stepping a plant, and the robot's reported pose is logged as the
/// true pose (and is the ground-truth feedback).
RunResult RunClosedLoop(const Scenario& scenario, const Reference& reference, RobotHardware& robot,
                        SimulatedPlant* plant);

/// Builds the scenario's reference and backend, and runs it.
RunResult RunScenario(const Scenario& scenario);

/// The planned references of a batch of runs, shared by the runs that plan the same path (the
/// same waypoints and planner limits): a study's runs mostly share a handful of paths, and
/// planning one (BM_PlanPaperPath) costs more than the kinematic robot's whole run. A plan is a
/// pure function of its waypoints and limits, so a run gives the same bytes from a shared plan
/// as from its own. Other reference types are cheap and built per run. It keeps the `capacity`
/// paths planned last (a study of drawn paths plans a new one for nearly every run).
/// Thread-safe: runs on every core share one.
class ReferenceCache {
 public:
  explicit ReferenceCache(std::size_t capacity = 16) : capacity_(capacity) {}

  /// The scenario's reference: a kept plan when one matches, else built (and kept, if planned).
  std::shared_ptr<const Reference> Get(const ReferenceSpec& spec);
  /// How many plans were built, for the tests.
  std::size_t plans_built() const;

 private:
  struct Entry {
    std::vector<Eigen::Vector2d> waypoints_m;
    PlannerLimits limits;
    std::shared_ptr<const Reference> reference;
  };
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::deque<Entry> entries_;  // the oldest first
  std::size_t built_ = 0;
};

/// RunScenario with its reference from `references`.
RunResult RunScenario(const Scenario& scenario, ReferenceCache& references);

/// The scenario's robot: the backend (with the plant's parameter errors applied) behind the
/// motion firmware (unless `robot.firmware: ideal`) and seen through the command and sensor
/// disturbances, as a HAL robot that is also a simulated plant.
struct Backend {
  std::unique_ptr<RobotHardware> inner;       ///< the backend itself
  SimulatedPlant* inner_plant = nullptr;      ///< the same object seen as a plant
  std::unique_ptr<FirmwareRobot> firmware;    ///< the backend behind the motion firmware
  std::unique_ptr<DisturbedRobot> disturbed;  ///< the backend behind its disturbances
  RobotHardware* robot = nullptr;             ///< what the runner talks to
  SimulatedPlant* plant = nullptr;            ///< what the runner steps (none on arcos)
};
/// With `with_firmware` false the motion firmware is left out even when the scenario has it
/// (`twistbench serve` runs its own, the ARCOS firmware, in front of the backend).
Backend MakeBackend(const Scenario& scenario, bool with_firmware = true);

/// The plant's model: the believed one (the model file) with `parameter_errors` applied.
RobotModel PlantModel(const Scenario& scenario);

struct BackendFactory;
struct MadeRobot;
/// The factory of a backend (its folder's `backend.cpp`; sim/hal/backend_factory.hpp).
const BackendFactory& FactoryOf(BackendType type);

/// The scenario's robot: its backend's own config filled from the scenario (its folder's
/// `config.cpp`), then made by its factory; `plant_model` is the model with the parameter
/// errors applied (PlantModel).
MadeRobot MakeRobot(const Scenario& scenario, const RobotModel& plant_model);

}  // namespace twistbench
