#include "controller/odometry.hpp"

#include <cmath>

#include "controller/check.hpp"

namespace twistbench {

Odometry::Odometry(const OdometryConfig& config, const Pose2& initial_pose)
    : config_(config), pose_(initial_pose), heading_rad_(initial_pose.theta_rad) {
  TB_DEMAND(config.geometry.wheel_radius_m > 0.0 && config.geometry.track_m > 0.0);
  TB_DEMAND(config.ticks_per_wheel_rev > 0.0);
  TB_DEMAND(config.gyro_weight >= 0.0 && config.gyro_weight <= 1.0);
  pose_.theta_rad = WrapAngle(initial_pose.theta_rad);
}

void Odometry::Update(const std::array<std::int64_t, 2>& ticks, double gyro_angle_rad) {
  if (!started_) {
    started_ = true;
    last_ticks_ = ticks;
    last_gyro_rad_ = gyro_angle_rad;
    return;
  }
  // wheel rotation since the last update
  const double rad_per_tick = 2.0 * std::numbers::pi / config_.ticks_per_wheel_rev;
  const double d_right = static_cast<double>(ticks[0] - last_ticks_[0]) * rad_per_tick;
  const double d_left = static_cast<double>(ticks[1] - last_ticks_[1]) * rad_per_tick;
  last_ticks_ = ticks;
  const double r = config_.geometry.wheel_radius_m;
  const double ds = 0.5 * r * (d_right + d_left);

  // heading increment: gyro and encoders blended
  const double dth_encoders = r * (d_right - d_left) / config_.geometry.track_m;
  const double dth_gyro = gyro_angle_rad - last_gyro_rad_;
  last_gyro_rad_ = gyro_angle_rad;
  const double w = config_.gyro_weight;
  const double dth = w * dth_gyro + (1.0 - w) * dth_encoders;

  // along the arc of length ds turning by dth (chord of length ds sinc(dth/2) at the mid heading)
  const double half = 0.5 * dth;
  const double chord = std::abs(half) < 1e-9 ? ds : ds * std::sin(half) / half;
  pose_.x_m += chord * std::cos(heading_rad_ + half);
  pose_.y_m += chord * std::sin(heading_rad_ + half);
  heading_rad_ += dth;
  pose_.theta_rad = WrapAngle(heading_rad_);
}

}  // namespace twistbench
