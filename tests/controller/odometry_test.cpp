#include "controller/odometry.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "common/unicycle.hpp"

namespace twistbench {
namespace {

constexpr double kTicksPerRev = 76600.0;
const DriveGeometry kGeometry{0.0975, 0.33};

std::array<std::int64_t, 2> Ticks(double right_rad, double left_rad) {
  const double per_rad = kTicksPerRev / (2.0 * M_PI);
  return {static_cast<std::int64_t>(std::floor(right_rad * per_rad)),
          static_cast<std::int64_t>(std::floor(left_rad * per_rad))};
}

// drives constant wheel speeds and feeds the odometry every `dt`; the true pose is the exact arc
struct Drive {
  Pose2 truth;
  Pose2 estimate;
};

Drive DriveArc(double gyro_weight, double v, double w, double seconds, double dt,
               const DriveGeometry& believed = kGeometry) {
  Odometry odom({believed, kTicksPerRev, gyro_weight}, Pose2{});
  const WheelSpeeds wheels = WheelSpeedsFromTwist({v, w}, kGeometry);
  const auto n = static_cast<int>(std::llround(seconds / dt));
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    odom.Update(Ticks(wheels.right_radps * t, wheels.left_radps * t), w * t);
  }
  return {testing::MoveUnicycle(Pose2{}, v, w, seconds), odom.pose()};
}

// a circle of radius 0.6 m for 10 s from encoders and gyro at 10 Hz: the arc update is exact
// for constant v and w, so only quantisation (1 tick = 8.2e-5 rad, 8e-6 m of tyre) remains
TEST(OdometryTest, ArcIsExactUpToQuantisation) {
  for (double weight : {0.0, 0.5, 1.0}) {
    const Drive d = DriveArc(weight, 0.3, 0.5, 10.0, 0.1);
    EXPECT_NEAR(d.estimate.x_m, d.truth.x_m, 1e-4) << weight;
    EXPECT_NEAR(d.estimate.y_m, d.truth.y_m, 1e-4) << weight;
    EXPECT_NEAR(d.estimate.theta_rad, WrapAngle(d.truth.theta_rad), 1e-3) << weight;
  }
}

// a 5 % too large believed wheel radius stretches every distance by 5 %; with gyro heading the
// shape is kept and only the scale is off
TEST(OdometryTest, WheelRadiusErrorScalesDistance) {
  DriveGeometry believed = kGeometry;
  believed.wheel_radius_m *= 1.05;
  const Drive d = DriveArc(1.0, 0.3, 0.0, 10.0, 0.1, believed);
  EXPECT_NEAR(d.estimate.x_m, 1.05 * 3.0, 1e-4);
  EXPECT_NEAR(d.estimate.y_m, 0.0, 1e-9);
}

// the encoder heading scales with R/L too; the gyro heading does not
TEST(OdometryTest, GyroWeightPicksTheHeadingSource) {
  DriveGeometry believed = kGeometry;
  believed.track_m *= 1.1;  // encoders under-read the turn by 1/1.1
  const Drive enc = DriveArc(0.0, 0.0, 0.5, 2.0, 0.1, believed);
  const Drive gyro = DriveArc(1.0, 0.0, 0.5, 2.0, 0.1, believed);
  EXPECT_NEAR(enc.estimate.theta_rad, 1.0 / 1.1, 1e-3);
  EXPECT_NEAR(gyro.estimate.theta_rad, 1.0, 1e-12);
}

TEST(OdometryTest, FirstUpdateSetsTheBaseline) {
  Odometry odom({kGeometry, kTicksPerRev, 1.0}, Pose2{1.0, 2.0, 3.0});
  odom.Update({123456, -98765}, 42.0);
  EXPECT_EQ(odom.pose().x_m, 1.0);
  EXPECT_EQ(odom.pose().y_m, 2.0);
  EXPECT_DOUBLE_EQ(odom.pose().theta_rad, 3.0);
}

}  // namespace
}  // namespace twistbench
