#pragma once
/// Dead reckoning from wheel encoders fused with a z gyro, as on the paper's real robot.
/// Pure computation: it is fed what the HAL read.

#include <array>
#include <cstdint>

#include "controller/types.hpp"

namespace twistbench {

/// What the odometry believes about the robot (it may differ from the plant).
struct OdometryConfig {
  DriveGeometry geometry;            ///< believed wheel radius and track
  double ticks_per_wheel_rev = 0.0;  ///< encoder counts per wheel revolution (> 0)
  /// Share of each heading increment taken from the gyro; the rest from the encoders
  /// (R (dphi_R - dphi_L) / L). 1: gyro only, 0: encoders only.
  double gyro_weight = 1.0;
};

/// Integrates the pose of the axle centre from encoder and gyro increments.
class Odometry {
 public:
  /// Preconditions: geometry positive, ticks_per_wheel_rev > 0, gyro_weight in [0, 1].
  Odometry(const OdometryConfig& config, const Pose2& initial_pose);

  /// Takes cumulative encoder ticks [right, left] and the cumulative gyro angle (rad). The first
  /// call only sets the baseline; later calls integrate the increments since the previous one
  /// along an arc (exact for constant v and w over the interval).
  void Update(const std::array<std::int64_t, 2>& ticks, double gyro_angle_rad);

  /// Current pose estimate; heading wrapped to (-pi, pi].
  const Pose2& pose() const { return pose_; }

 private:
  OdometryConfig config_;
  Pose2 pose_;
  double heading_rad_ = 0.0;  // unwrapped
  bool started_ = false;
  std::array<std::int64_t, 2> last_ticks_{};
  double last_gyro_rad_ = 0.0;
};

}  // namespace twistbench
