// The simulated robot on each physics engine (Bullet, MuJoCo): the same checks against first
// principles and the model file's data, from rest and from motion, on both.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/config_fixtures.hpp"
#include "common/engines.hpp"
#include "common/pioneer_model.hpp"
#include "sim/bullet/bullet_robot.hpp"
#include "sim/loader/scenario_loader.hpp"
#include "sim/mujoco/mujoco_robot.hpp"
#include "sim/plant/drive_train.hpp"

namespace twistbench {
namespace {

using testing::Measured;
using testing::PioneerModel;

using testing::EngineName;

class EngineRobotTest : public ::testing::TestWithParam<BackendType> {
 protected:
  void SetUp() override {
    config_.model = PioneerModel();
    Make();
  }
  void Make() {
    MadeRobot made = testing::MakeEngine(GetParam(), config_);
    ASSERT_NE(made.plant, nullptr);
    plant_ = made.plant;
    robot_ = std::move(made.robot);
    ASSERT_TRUE(robot_->Configure().ok);
    ASSERT_TRUE(robot_->Activate().ok);
    trail_.clear();
    peak_torque_ = 0.0;
  }
  // what a measurement is called in the output: the engine's name first
  std::string Name(const std::string& what) const {
    return std::string(BackendName(GetParam())) + ": " + what;
  }
  void Note(const std::string& what, double value) const { Measured(Name(what).c_str(), value); }
  // holds a body twist for `seconds` at the default physics rate, recording the pose every
  // 10 ms and the largest |motor torque|
  void Drive(const Twist2& twist, double seconds) {
    robot_->Write(0.0, WheelSpeedsFromTwist(twist, config_.model.geometry));
    const auto steps = static_cast<long>(std::llround(seconds * config_.physics_rate_hz));
    const auto every = static_cast<long>(std::llround(0.01 * config_.physics_rate_hz));
    for (long k = 0; k < steps; ++k) {
      plant_->Step(1.0 / config_.physics_rate_hz);
      const PlantTelemetry t = plant_->Telemetry();
      peak_torque_ =
          std::max({peak_torque_, std::abs(t.motor_torque_nm[0]), std::abs(t.motor_torque_nm[1])});
      if (k % every == 0) trail_.push_back(plant_->GroundTruthPose());
    }
  }
  // heading turned so far, unwrapped, from the (noise-free, bias-free) gyro
  double Yaw() { return Read(0.0).gyro_angle_rad; }
  SensorState Read(double t_s) {
    SensorState s;
    EXPECT_TRUE(robot_->Read(t_s, s).ok);
    return s;
  }
  double MaxTorque() const { return WheelDrive(config_.model).max_torque_nm(); }

  PlantConfig config_;
  std::unique_ptr<RobotHardware> robot_;
  SimulatedPlant* plant_ = nullptr;
  std::vector<Pose2> trail_;
  double peak_torque_ = 0.0;
};

// 3 m less the ~0.1 s the velocity loop takes to reach the set-point (~15 mm): 2 %
TEST_P(EngineRobotTest, StraightCoversItsDistance) {
  Drive({0.3, 0.0}, 10.0);
  const Pose2 p = plant_->GroundTruthPose();
  Note("straight distance error, %", 100.0 * (std::hypot(p.x_m, p.y_m) - 3.0) / 3.0);
  Note("straight lateral drift, m", p.y_m);
  EXPECT_NEAR(std::hypot(p.x_m, p.y_m), 3.0, 0.02 * 3.0);
  // heading is open loop here (each wheel has its own velocity loop); measured: no drift
  // (under 0.1 mm over the 3 m), allowed 1 % of the distance
  EXPECT_NEAR(p.y_m, 0.0, 0.03);
  EXPECT_LE(peak_torque_, MaxTorque() + 1e-12);
}

TEST_P(EngineRobotTest, SpinInPlaceTurnsItsAngle) {
  const double w = 0.5;
  Drive({0.0, w}, 4.0 * M_PI / w);
  Note("spin yaw error, %", 100.0 * (Yaw() - 4.0 * M_PI) / (4.0 * M_PI));
  EXPECT_NEAR(Yaw(), 4.0 * M_PI, 0.03 * 4.0 * M_PI);
  // in place: the axle centre wanders by less than 2 cm
  const Pose2 p = plant_->GroundTruthPose();
  EXPECT_LT(std::hypot(p.x_m, p.y_m), 0.02);
}

// the drive saturates: 2 m/s asked, the top speed (~1.2 m/s, models/pioneer3dx.yaml) obtained,
// with the motors at their torque limit on the way and never above it
TEST_P(EngineRobotTest, FastCommandSaturatesAtTopSpeed) {
  Drive({2.0, 0.0}, 6.0);
  const Twist2 v = plant_->GroundTruthTwist();
  Note("top speed, m/s", v.v_mps);
  EXPECT_GT(v.v_mps, 1.1);
  EXPECT_LT(v.v_mps, 1.25);
  EXPECT_LE(peak_torque_, MaxTorque() + 1e-12);
  EXPECT_GT(peak_torque_, 0.95 * MaxTorque());
}

TEST_P(EngineRobotTest, ZeroCommandStaysPut) {
  const Pose2 start = plant_->GroundTruthPose();
  Drive({0.0, 0.0}, 30.0);
  const Pose2 end = plant_->GroundTruthPose();
  Note("creep in 30 s at rest, m", std::hypot(end.x_m - start.x_m, end.y_m - start.y_m));
  EXPECT_LT(std::hypot(end.x_m - start.x_m, end.y_m - start.y_m), 1e-3);
  EXPECT_LT(std::abs(end.theta_rad - start.theta_rad), 1e-3);
}

// once stopped it stays stopped: after a turn, a spin or a sideways push (below the friction
// limit) and a second's braking, it moves under 1 mm and 0.1 deg in the next 5 s. Hinges whose
// wheels had too little inertia about their radial axes used to stay squeezed against saturated
// tyre friction, creeping at 3-5 mm/s and 0.3-0.9 deg/s for ever (docs/bullet.md)
TEST_P(EngineRobotTest, ComesToRestAfterATurnOrAPush) {
  // 25 N sideways for 0.5 s at the axle centre, world frame
  const DisturbanceSpec push = testing::Disturbance(
      "{type: force, profile: pulse, start_s: 0.5, duration_s: 0.5, force_n: [0, 25, 0]}");
  struct Case {
    const char* name;
    Twist2 twist;
    bool pushed;
  };
  for (const Case& c : {Case{"arc", {0.3, 0.3}, false}, Case{"spin", {0.0, 1.0}, false},
                        Case{"push", {0.0, 0.0}, true}}) {
    config_.disturbances.clear();
    if (c.pushed) config_.disturbances.push_back(push);
    Make();
    Drive({0.0, 0.0}, 0.5);
    Drive(c.twist, c.pushed ? 0.5 : 2.0);
    Drive({0.0, 0.0}, 1.0);
    const Pose2 a = plant_->GroundTruthPose();
    Drive({0.0, 0.0}, 5.0);
    const Pose2 b = plant_->GroundTruthPose();
    const double moved = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    const double turned = std::abs(std::remainder(b.theta_rad - a.theta_rad, 2.0 * M_PI));
    Note(std::string("creep in 5 s after stopping, ") + c.name + ", m", moved);
    EXPECT_LT(moved, 1e-3) << c.name;
    EXPECT_LT(turned, DegToRad(0.1)) << c.name;
  }
}

// constant (v, w) traces a circle of radius v / w: after the first second, every recorded point
// lies within 2 % of the radius from the circle's centre (a polygon or a drifting spiral would not)
TEST_P(EngineRobotTest, ConstantTwistTracesACircle) {
  const double v = 0.3, w = 0.5, radius = v / w;
  Drive({v, w}, 1.0);
  trail_.clear();
  Drive({v, w}, 2.0 * M_PI / w);  // one full turn
  double cx = 0.0, cy = 0.0;
  for (const Pose2& p : trail_) {
    cx += p.x_m;
    cy += p.y_m;
  }
  cx /= static_cast<double>(trail_.size());
  cy /= static_cast<double>(trail_.size());
  double lo = INFINITY, hi = 0.0;
  for (const Pose2& p : trail_) {
    const double r = std::hypot(p.x_m - cx, p.y_m - cy);
    lo = std::min(lo, r);
    hi = std::max(hi, r);
    EXPECT_NEAR(r, radius, 0.02 * radius);
  }
  Note("circle radius error (min), %", 100.0 * (lo - radius) / radius);
  Note("circle radius error (max), %", 100.0 * (hi - radius) / radius);
  // the centre is to the left of the start, as for the ideal unicycle: (0, radius)
  EXPECT_NEAR(cx, 0.0, 0.03);
  EXPECT_NEAR(cy, radius, 0.03);
}

// the caster never blocks a turn: after driving forward, backward, then spinning either way, the
// yaw rate reaches the command within half a second, and a steady spin takes no more torque
// than the drive's own friction. A caster that dragged instead of rolling (its friction 0.5 on
// its ~23 N share of the weight, 0.216 m behind the axle) would need about 0.7 N m a wheel; the
// drive's Coulomb and viscous friction at the spin's 1.7 rad/s wheel speed is 0.09 N m
TEST_P(EngineRobotTest, CasterNeverBlocksATurn) {
  Drive({0.4, 0.0}, 2.0);
  Drive({-0.3, 0.0}, 2.0);
  for (const double w : {1.0, -1.0, 2.0}) {
    Drive({0.0, w}, 0.5);
    EXPECT_NEAR(plant_->GroundTruthTwist().w_radps, w, 0.05 * std::abs(w)) << w;
    Drive({0.0, w}, 1.0);
    EXPECT_NEAR(plant_->GroundTruthTwist().w_radps, w, 0.05 * std::abs(w)) << w;
  }
  // steady spin at 1 rad/s: mean |torque| over 1 s
  Drive({0.0, 1.0}, 1.0);
  double sum = 0.0;
  const int steps = static_cast<int>(std::lround(config_.physics_rate_hz));
  for (int k = 0; k < steps; ++k) {
    plant_->Step(1.0 / config_.physics_rate_hz);
    const PlantTelemetry t = plant_->Telemetry();
    sum += 0.5 * (std::abs(t.motor_torque_nm[0]) + std::abs(t.motor_torque_nm[1]));
  }
  Note("mean |motor torque| in a steady 1 rad/s spin, N m", sum / steps);
  EXPECT_LT(sum / steps, 0.25);
}

// quantised ticks: integers that follow the wheel angle to within one tick, forward positive
TEST_P(EngineRobotTest, EncodersCountForwardInWholeTicks) {
  Drive({0.3, 0.0}, 2.0);
  const SensorState s = Read(2.0);
  const double expected = 0.3 * 2.0 / config_.model.geometry.wheel_radius_m / (2.0 * M_PI) *
                          config_.model.encoder_ticks_per_wheel_rev;
  for (int i = 0; i < 2; ++i) {
    EXPECT_GT(s.encoder_ticks[i], 0);
    EXPECT_NEAR(static_cast<double>(s.encoder_ticks[i]), expected, 0.02 * expected);
  }
  // wheel speeds from ticks between two reads
  Drive({0.3, 0.0}, 0.1);
  const SensorState s2 = Read(2.1);
  EXPECT_NEAR(s2.wheel_speeds.right_radps, 0.3 / config_.model.geometry.wheel_radius_m, 0.05);
}

// a gyro bias shows up in the integrated angle as bias * time; noise is seeded
TEST_P(EngineRobotTest, GyroBiasAndSeededNoise) {
  config_.sensors.gyro_bias_radps = 0.01;
  Make();
  Drive({0.0, 0.0}, 10.0);
  EXPECT_NEAR(Yaw(), 0.1, 1e-3);

  auto noisy_angle = [&](std::uint64_t seed) {
    config_.sensors.gyro_bias_radps = 0.0;
    config_.sensors.gyro_noise_std_radps = 0.01;
    config_.seed = seed;
    Make();
    Drive({0.0, 0.0}, 1.0);
    return Yaw();
  };
  const double a = noisy_angle(1), b = noisy_angle(1), c = noisy_angle(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, 0.0);
}

TEST_P(EngineRobotTest, TwoWorldsStepIdentically) {
  Drive({0.4, 0.3}, 5.0);
  const Pose2 a = plant_->GroundTruthPose();
  Make();
  Drive({0.4, 0.3}, 5.0);
  const Pose2 b = plant_->GroundTruthPose();
  EXPECT_EQ(a.x_m, b.x_m);
  EXPECT_EQ(a.y_m, b.y_m);
  EXPECT_EQ(a.theta_rad, b.theta_rad);
}

TEST_P(EngineRobotTest, InitialPoseIsWhereTheAxleStands) {
  config_.initial_pose = {1.5, -2.0, 2.5};
  Make();
  Drive({0.0, 0.0}, 0.5);
  const Pose2 p = plant_->GroundTruthPose();
  EXPECT_NEAR(p.x_m, 1.5, 1e-3);
  EXPECT_NEAR(p.y_m, -2.0, 1e-3);
  EXPECT_NEAR(p.theta_rad, 2.5, 1e-3);
}

// lower lateral friction (Bullet's anisotropic friction along the axle) lets the wheels slide
// sideways more in a fast turn
TEST(BulletRobotTest, LateralFrictionGovernsSideSlip) {
  BulletRobotConfig config_;
  config_.physics_rate_hz = 1000.0;  // stepped at 1 ms below
  std::unique_ptr<BulletRobot> robot_;
  auto peak_side_slip = [&](double lateral) {
    config_.model.wheel_lateral_friction = lateral;
    robot_ = std::make_unique<BulletRobot>(config_);
    robot_->Configure();
    robot_->Activate();
    robot_->Write(0.0, WheelSpeedsFromTwist({1.0, 3.0}, config_.model.geometry));
    double peak = 0.0;
    for (int k = 0; k < 2000; ++k) {
      robot_->Step(1e-3);
      const PlantTelemetry t = robot_->Telemetry();
      peak = std::max({peak, std::abs(t.lateral_slip_mps[0]), std::abs(t.lateral_slip_mps[1])});
    }
    return peak;
  };
  config_.model = PioneerModel();
  const double grippy = peak_side_slip(0.9);
  const double slippery = peak_side_slip(0.1);
  Measured("peak lateral slip, lateral friction 0.9, m/s", grippy);
  Measured("peak lateral slip, lateral friction 0.1, m/s", slippery);
  EXPECT_GT(slippery, 3.0 * grippy);
}

// a step MuJoCo cannot take (here a force of 1e300 N: a non-finite acceleration, which MuJoCo
// answers by resetting the world) ends the simulation: every read after it fails with why, and
// the sensors keep what they had
TEST(MujocoRobotTest, AnUnstableStepFailsEveryReadWithWhy) {
  MujocoRobotConfig config;
  config.model = PioneerModel();
  config.physics_rate_hz = 1000.0;  // stepped at 1 ms below
  config.disturbances.push_back(
      testing::Disturbance("{type: force, start_s: 0.5, duration_s: 0.1, force_n: [1e300, 0, 0]}"));
  MujocoRobot robot(config);
  ASSERT_TRUE(robot.Configure().ok);
  ASSERT_TRUE(robot.Activate().ok);
  ASSERT_TRUE(robot.Write(0.0, WheelSpeeds{2.0, 2.0}).ok);
  SensorState s;
  for (int k = 0; k < 500; ++k) robot.Step(1e-3);
  ASSERT_TRUE(robot.Read(0.5, s).ok);
  const auto ticks = s.encoder_ticks;
  for (int k = 0; k < 10; ++k) robot.Step(1e-3);
  const HalStatus st = robot.Read(0.51, s);
  EXPECT_FALSE(st.ok);
  EXPECT_EQ(st.message.rfind("mujoco: a non-finite ", 0), 0u) << st.message;
  EXPECT_NE(st.message.find("at t = 0.50"), std::string::npos) << st.message;
  EXPECT_GE(s.encoder_ticks[0], ticks[0]);  // never a tick from a reset or a NaN
}

INSTANTIATE_TEST_SUITE_P(Engines, EngineRobotTest, ::testing::ValuesIn(testing::Engines()),
                         EngineName);

}  // namespace
}  // namespace twistbench
