// The dynamic backend against the closed-form solutions of its own equations: a first-order lag
// from rest and from motion, the coupled steady state, and the unicycle's circle.
#include "sim/dynamic/dynamic_robot.hpp"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

const DriveGeometry kGeometry{0.0975, 0.33};
// the published Pioneer 3-DX set (the model file's default)
const std::array<double, 6> kTheta = {0.5338, 0.2168, -0.0134, 0.9560, -0.0843, 1.0590};

std::unique_ptr<DynamicRobot> Active(const std::array<double, 6>& theta = kTheta) {
  auto robot = std::make_unique<DynamicRobot>(kGeometry, theta, Pose2{});
  EXPECT_TRUE(robot->Configure().ok);
  EXPECT_TRUE(robot->Activate().ok);
  return robot;
}

void Command(DynamicRobot& robot, double v, double w) {
  ASSERT_TRUE(robot.Write(0.0, WheelSpeedsFromTwist({v, w}, kGeometry)).ok);
}

// w = 0 keeps both couplings out: v follows u/th4 (1 - exp(-t th4/th1)) exactly
TEST(DynamicRobotTest, AStepFromRestIsTheFirstOrderLag) {
  auto robot_ptr = Active();
  DynamicRobot& robot = *robot_ptr;
  Command(robot, 0.3, 0.0);
  const double gain = 1.0 / kTheta[3], tau = kTheta[0] / kTheta[3];
  for (int k = 1; k <= 3000; ++k) {
    robot.Step(1e-3);
    const double t = 1e-3 * k;
    EXPECT_NEAR(robot.GroundTruthTwist().v_mps, 0.3 * gain * (1.0 - std::exp(-t / tau)), 1e-12);
    EXPECT_EQ(robot.GroundTruthTwist().w_radps, 0.0);
  }
}

// from motion: at the steady v of one command, a second one decays towards its own steady v
// with the same time constant; and w alone with th2/th6
TEST(DynamicRobotTest, AStepFromMotionDecaysFromWhereItWas) {
  auto robot_ptr = Active();
  DynamicRobot& robot = *robot_ptr;
  Command(robot, 0.4, 0.0);
  for (int k = 0; k < 20000; ++k) robot.Step(1e-3);  // 20 s: 36 time constants
  const double v0 = robot.GroundTruthTwist().v_mps;
  EXPECT_NEAR(v0, 0.4 / kTheta[3], 1e-12);
  Command(robot, 0.1, 0.0);
  const double tau = kTheta[0] / kTheta[3], v1 = 0.1 / kTheta[3];
  for (int k = 1; k <= 2000; ++k) {
    robot.Step(1e-3);
    EXPECT_NEAR(robot.GroundTruthTwist().v_mps, v1 + (v0 - v1) * std::exp(-1e-3 * k / tau), 1e-12);
  }
  // spinning in place, w^2 drives v through th3: with th3 = 0, v stays 0 and w is a lag alone
  auto spin_ptr = Active({kTheta[0], kTheta[1], 0.0, kTheta[3], kTheta[4], kTheta[5]});
  DynamicRobot& spin = *spin_ptr;
  Command(spin, 0.0, 0.8);
  const double tau_w = kTheta[1] / kTheta[5];
  for (int k = 1; k <= 1000; ++k) {
    spin.Step(1e-3);
    EXPECT_NEAR(spin.GroundTruthTwist().w_radps,
                0.8 / kTheta[5] * (1.0 - std::exp(-1e-3 * k / tau_w)),
                1e-10);  // RK4, h/tau = 1/200
  }
}

// driving and turning: the steady state solves both equations with their couplings, and the
// pose runs round the circle of radius v / w
TEST(DynamicRobotTest, TheCoupledSteadyStateSolvesTheModel) {
  // couplings ten times the published ones, so that they matter
  const std::array<double, 6> th = {0.5338, 0.2168, -0.134, 0.9560, -0.843, 1.0590};
  auto robot_ptr = Active(th);
  DynamicRobot& robot = *robot_ptr;
  const double uv = 0.3, uw = 0.6;
  Command(robot, uv, uw);
  for (int k = 0; k < 30000; ++k) robot.Step(1e-3);
  const Twist2 x = robot.GroundTruthTwist();
  EXPECT_NEAR(th[2] * x.w_radps * x.w_radps - th[3] * x.v_mps + uv, 0.0, 1e-12);
  EXPECT_NEAR(-th[4] * x.v_mps * x.w_radps - th[5] * x.w_radps + uw, 0.0, 1e-12);
  // the couplings moved it off the uncoupled steady state
  EXPECT_GT(std::abs(x.v_mps - uv / th[3]), 1e-3);
  EXPECT_GT(std::abs(x.w_radps - uw / th[5]), 1e-3);
  // at the steady twist the pose keeps a circle about a fixed centre
  const Pose2 p0 = robot.GroundTruthPose();
  const double r = x.v_mps / x.w_radps;
  const double cx = p0.x_m - r * std::sin(p0.theta_rad), cy = p0.y_m + r * std::cos(p0.theta_rad);
  for (int k = 0; k < 5000; ++k) {
    robot.Step(1e-3);
    const Pose2 p = robot.GroundTruthPose();
    EXPECT_NEAR(std::hypot(p.x_m - cx, p.y_m - cy), r, 1e-9);
  }
  // its sensors: the wheels of the twist, the gyro's rate
  SensorState s;
  ASSERT_TRUE(robot.Read(35.0, s).ok);
  const Twist2 seen = TwistFromWheelSpeeds(s.wheel_speeds, kGeometry);
  EXPECT_NEAR(seen.v_mps, robot.GroundTruthTwist().v_mps, 1e-12);
  EXPECT_NEAR(s.gyro_z_radps, robot.GroundTruthTwist().w_radps, 1e-15);
}

TEST(DynamicRobotTest, RefusesANonFiniteCommand) {
  auto robot_ptr = Active();
  DynamicRobot& robot = *robot_ptr;
  EXPECT_FALSE(robot.Write(0.0, {NAN, 1.0}).ok);
}

}  // namespace
}  // namespace twistbench
