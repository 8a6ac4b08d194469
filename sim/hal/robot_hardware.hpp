#pragma once
/// The hardware abstraction layer (HAL), after ros2_control's hardware_interface: a
/// non-copyable robot with a lifecycle, read() of what the controller side may see and write()
/// of wheel angular-velocity commands. No simulator types appear here, so a real robot plugs in
/// beside the simulated backends.

#include <array>
#include <cstdint>
#include <string>

#include "controller/types.hpp"

namespace twistbench {

/// What the controller side may see of the robot at one read().
struct SensorState {
  double t_s = 0.0;                             ///< time of the reading
  std::array<std::int64_t, 2> encoder_ticks{};  ///< [right, left] cumulative ticks
  double ticks_per_wheel_rev = 0.0;             ///< encoder resolution (0: no encoders)
  WheelSpeeds wheel_speeds;                     ///< wheel speed estimates
  double gyro_z_radps = 0.0;                    ///< z gyro rate, latest sample
  double gyro_angle_rad = 0.0;                  ///< z gyro rate integrated since start (unwrapped)
  bool has_reported_pose = false;               ///< the robot reports its own pose estimate
  Pose2 reported_pose;                          ///< the robot's pose estimate (e.g. ARCOS SIP)
};

/// Result of a lifecycle transition or a read/write.
struct HalStatus {
  bool ok = true;
  std::string message;  ///< why, when !ok
  static HalStatus Ok() { return {}; }
  static HalStatus Error(std::string why) { return {false, std::move(why)}; }
};

/// A robot behind the HAL. Public methods are non-virtual: they check the lifecycle state and
/// call the Do...() hooks a backend implements.
class RobotHardware {
 public:
  enum class State { kUnconfigured, kInactive, kActive };

  RobotHardware() = default;
  RobotHardware(const RobotHardware&) = delete;
  RobotHardware& operator=(const RobotHardware&) = delete;
  virtual ~RobotHardware() = default;

  /// kUnconfigured -> kInactive.
  HalStatus Configure();
  /// kInactive -> kActive: commands are accepted from now on.
  HalStatus Activate();
  /// kActive -> kInactive: the robot is stopped.
  HalStatus Deactivate();

  /// Sensor state at time t_s into `out` (needs kInactive or kActive); an error when the robot
  /// cannot be read (a dead link), `out` then holds what is known.
  HalStatus Read(double t_s, SensorState& out);
  /// Wheel angular-velocity command, held until the next Write() (needs kActive).
  HalStatus Write(double t_s, const WheelSpeeds& command);

  State state() const { return state_; }

  /// How fast the robot's own clock runs, in times real time, for the runner to pace the
  /// periods to the wall clock: 0 for a model the runner steps (no pacing; the default), 1 for
  /// a real robot, more for a simulator serving faster than real time. A robot in front of
  /// another (the firmware, the disturbances) reports the one behind it.
  virtual double WallClockSpeed() const { return 0.0; }

 protected:
  virtual HalStatus DoConfigure() { return HalStatus::Ok(); }
  virtual HalStatus DoActivate() { return HalStatus::Ok(); }
  virtual HalStatus DoDeactivate() { return HalStatus::Ok(); }
  virtual HalStatus DoRead(double t_s, SensorState& out) = 0;
  virtual HalStatus DoWrite(double t_s, const WheelSpeeds& command) = 0;

 private:
  State state_ = State::kUnconfigured;
};

/// What only a simulator knows about its robot, for the recorder: [right, left] per wheel.
struct PlantTelemetry {
  std::array<double, 2> motor_torque_nm{};   ///< drive torque at the wheel (motor side)
  std::array<double, 2> slip_ratio{};        ///< (omega R - v_x) / max(|omega R|, |v_x|)
  std::array<double, 2> lateral_slip_mps{};  ///< wheel-centre velocity along the axle
};

/// The simulator side of a simulated robot: stepping and ground truth. The runner steps it; the
/// controller never sees it. Ground truth goes to the recorder only.
class SimulatedPlant {
 public:
  virtual ~SimulatedPlant() = default;
  /// Advances the plant by dt_s with the held command.
  virtual void Step(double dt_s) = 0;
  /// True pose of the axle centre in W.
  virtual Pose2 GroundTruthPose() const = 0;
  /// True body velocity.
  virtual Twist2 GroundTruthTwist() const = 0;
  /// Torques and slip (zero where the model has none).
  virtual PlantTelemetry Telemetry() const { return {}; }
};

/// The ideal sensors of a robot model without noise (the kinematic and dynamic robots): the
/// wheel speeds, a gyro of the true rate and unwrapped heading, the exact pose, and encoders of
/// the wheel angles [right, left] in ticks of 1e-6 rad.
void ReadIdealSensors(double t_s, const WheelSpeeds& wheels, double w_radps,
                      double heading_unwrapped_rad, const Pose2& pose,
                      const double (&wheel_angle_rad)[2], SensorState& out);

}  // namespace twistbench
