#pragma once
/// The paper's ideal unicycle (eq. 1) behind the HAL: wheels follow their commands at once, no
/// slip, no inertia. Its reported pose is the exact integrated pose (ideal odometry).

#include "controller/types.hpp"
#include "sim/hal/robot_hardware.hpp"

namespace twistbench {

/// What the kinematic robot is built from (robot.backend: kinematic).
struct KinematicRobotConfig {
  DriveGeometry geometry;  ///< the plant's (the model with the parameter errors)
  Pose2 initial_pose;
};

class KinematicRobot final : public RobotHardware, public SimulatedPlant {
 public:
  /// Preconditions: geometry positive.
  KinematicRobot(const DriveGeometry& geometry, const Pose2& initial_pose);

  void Step(double dt_s) override;
  Pose2 GroundTruthPose() const override { return pose_; }
  Twist2 GroundTruthTwist() const override { return twist_; }

 protected:
  HalStatus DoDeactivate() override;
  HalStatus DoRead(double t_s, SensorState& out) override;
  HalStatus DoWrite(double t_s, const WheelSpeeds& command) override;

 private:
  DriveGeometry geometry_;
  Pose2 pose_;
  ArcCache arc_;                            // the heading's sine and cosine, from the last step
  WheelSpeeds wheels_;                      // held command = actual wheel speeds
  Twist2 twist_;                            // body twist of wheels_
  double wheel_angle_rad_[2] = {0.0, 0.0};  // [right, left], for the encoder state
  double heading_unwrapped_rad_ = 0.0;      // for the ideal gyro
};

}  // namespace twistbench
