#pragma once
/// The Pioneer 3-DX as a Bullet rigid-body system behind the HAL: chassis with its mass, inertia
/// and centre-of-mass offset, two drive wheels on hinges driven by the drive train
/// (sim/plant/drive_train.hpp), a caster that turns freely, friction per contact pair from the
/// model file, quantised encoders and a z gyro. Written wheel speeds go straight to the
/// velocity loops: the motion firmware (sim/firmware/) sits in front. No Bullet type appears in
/// this header.

#include <cstdint>
#include <memory>
#include <vector>

#include "sim/hal/robot_hardware.hpp"
#include "sim/plant/plant_config.hpp"

namespace twistbench {

/// Everything the Bullet robot is built from: the engine-neutral part, and Bullet's solver.
struct BulletRobotConfig : PlantConfig {
  int solver_iterations = 10;  ///< sequential-impulse iterations per step
};

class BulletRobot final : public RobotHardware, public SimulatedPlant {
 public:
  /// Builds the world. Preconditions: a validated model, physics_rate_hz > 0.
  explicit BulletRobot(const BulletRobotConfig& config);
  ~BulletRobot() override;

  /// Drive train, then one fixed Bullet step of dt_s (which must be 1 / physics_rate_hz),
  /// then the sensors.
  void Step(double dt_s) override;
  Pose2 GroundTruthPose() const override;
  Twist2 GroundTruthTwist() const override;
  PlantTelemetry Telemetry() const override;

  /// One bare Bullet step of the same world, with no drive train and no sensors (for the
  /// benchmark that sets our closed loop against raw Bullet).
  void StepBulletOnly(double dt_s);

 protected:
  HalStatus DoDeactivate() override;
  HalStatus DoRead(double t_s, SensorState& out) override;
  HalStatus DoWrite(double t_s, const WheelSpeeds& command) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twistbench
