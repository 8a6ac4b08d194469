#pragma once
/// The Pioneer 3-DX in MuJoCo behind the HAL, the second physics engine beside Bullet
/// (sim/bullet/), built from the same model file as an MJCF written in memory: a chassis on a
/// free joint with its mass, inertia and centre-of-mass offset, two sphere wheels on hinges with
/// the motor rotor as the hinge's armature, a ball caster on a ball joint, friction per part
/// (the part's coefficient against the floor's, as in the Bullet world), Coulomb's elliptic
/// friction cone. The drive train and the sensors are the shared ones (sim/plant/), so the two
/// engines differ only in how they solve the bodies and their contacts. No MuJoCo type appears
/// in this header (docs/mujoco.md).

#include <memory>
#include <string>

#include "sim/hal/robot_hardware.hpp"
#include "sim/plant/plant_config.hpp"

namespace twistbench {

/// Everything the MuJoCo robot is built from (it has no settings of its own: the contact
/// parameters are fixed from measurement, the solver runs at MuJoCo's defaults: docs/mujoco.md).
struct MujocoRobotConfig : PlantConfig {};

class MujocoRobot final : public RobotHardware, public SimulatedPlant {
 public:
  /// Builds and compiles the model. Preconditions: a validated model (wheel_lateral_friction
  /// equal to wheel_friction: MuJoCo's contact friction is isotropic), physics_rate_hz > 0.
  /// Throws std::runtime_error with MuJoCo's message if it refuses the model.
  explicit MujocoRobot(const MujocoRobotConfig& config);
  ~MujocoRobot() override;

  /// Disturbances, drive train, one MuJoCo step of dt_s (which must be 1 / physics_rate_hz),
  /// then the sensors.
  void Step(double dt_s) override;
  Pose2 GroundTruthPose() const override;
  Twist2 GroundTruthTwist() const override;
  PlantTelemetry Telemetry() const override;

  /// One bare MuJoCo step of the same world, with no drive train and no sensors (for the
  /// benchmark that sets our closed loop against raw MuJoCo).
  void StepMujocoOnly();

  /// The MJCF the model was compiled from.
  const std::string& Mjcf() const;

 protected:
  HalStatus DoDeactivate() override;
  HalStatus DoRead(double t_s, SensorState& out) override;
  HalStatus DoWrite(double t_s, const WheelSpeeds& command) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twistbench
