#pragma once
/// The velocity response identified on real Pioneer 3-DX robots as a plant: De La Cruz and
/// Carelli's model, with the wheel commands' (v_ref, w_ref) as its input,
///
///   dv/dt = (th3/th1) w^2 - (th4/th1) v + v_ref/th1
///   dw/dt = -(th5/th2) v w - (th6/th2) w + w_ref/th2,
///
/// integrated by classical Runge-Kutta over each physics step with the command held, and the
/// pose as the unicycle of eq. (1) at (v, w), integrated exactly over the step (an arc) at the
/// step's mean twist. Its sensors are the kinematic robot's: ideal encoders of the wheel speeds
/// of (v, w), an ideal gyro, the exact pose.

#include <array>

#include "controller/types.hpp"
#include "sim/hal/robot_hardware.hpp"

namespace twistbench {

/// What the dynamic robot is built from (robot.backend: dynamic).
struct DynamicRobotConfig {
  DriveGeometry geometry;         ///< the plant's (the model with the parameter errors)
  std::array<double, 6> theta{};  ///< th1..th6 (robot.dynamic.theta)
  Pose2 initial_pose;
};

class DynamicRobot final : public RobotHardware, public SimulatedPlant {
 public:
  /// Preconditions: geometry positive; th1, th2, th4, th6 > 0.
  DynamicRobot(const DriveGeometry& geometry, const std::array<double, 6>& theta,
               const Pose2& initial_pose);

  void Step(double dt_s) override;
  Pose2 GroundTruthPose() const override { return pose_; }
  Twist2 GroundTruthTwist() const override { return twist_; }

  /// d(v, w)/dt at (v, w) under the command (v_ref, w_ref): the model's right-hand side.
  static Twist2 Derivative(const std::array<double, 6>& theta, const Twist2& at,
                           const Twist2& command);

 protected:
  HalStatus DoDeactivate() override;
  HalStatus DoRead(double t_s, SensorState& out) override;
  HalStatus DoWrite(double t_s, const WheelSpeeds& command) override;

 private:
  DriveGeometry geometry_;
  std::array<double, 6> theta_;
  Pose2 pose_;
  ArcCache arc_;                            // the heading's sine and cosine, from the last step
  Twist2 command_;                          ///< (v_ref, w_ref) of the held wheel command
  Twist2 twist_;                            ///< the body's (v, w)
  double wheel_angle_rad_[2] = {0.0, 0.0};  // [right, left], for the encoder state
  double heading_unwrapped_rad_ = 0.0;      // for the ideal gyro
};

}  // namespace twistbench
