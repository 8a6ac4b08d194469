#pragma once
/// A simulated robot behind the Pioneer's motion firmware: wraps a backend that drives its
/// wheels as commanded (the kinematic unicycle, the Bullet robot's velocity loops) and puts
/// MotionFirmware between the HAL's wheel commands and the backend, once per firmware cycle.
/// With `robot.firmware: ideal` the runner leaves it out.

#include "sim/firmware/motion_firmware.hpp"
#include "sim/hal/robot_hardware.hpp"

namespace twistbench {

class FirmwareRobot final : public RobotHardware, public SimulatedPlant {
 public:
  /// `robot` and `plant` are the same backend seen both ways; they must outlive this object.
  /// The firmware cycle is the model's cycle_s rounded to a whole number (>= 1) of physics
  /// steps of dt_s.
  FirmwareRobot(RobotHardware& robot, SimulatedPlant& plant, const FirmwareLimits& limits,
                const DriveGeometry& geometry, double dt_s);

  void Step(double dt_s) override;
  Pose2 GroundTruthPose() const override { return plant_.GroundTruthPose(); }
  Twist2 GroundTruthTwist() const override { return plant_.GroundTruthTwist(); }
  PlantTelemetry Telemetry() const override { return plant_.Telemetry(); }
  double WallClockSpeed() const override { return robot_.WallClockSpeed(); }

  const MotionFirmware& firmware() const { return firmware_; }
  int steps_per_cycle() const { return steps_per_cycle_; }

 protected:
  HalStatus DoConfigure() override { return robot_.Configure(); }
  HalStatus DoActivate() override;
  HalStatus DoDeactivate() override;
  HalStatus DoRead(double t_s, SensorState& out) override { return robot_.Read(t_s, out); }
  HalStatus DoWrite(double t_s, const WheelSpeeds& command) override;

 private:
  RobotHardware& robot_;
  SimulatedPlant& plant_;
  MotionFirmware firmware_;
  double dt_s_;
  int steps_per_cycle_;
  long steps_ = 0;
  int to_cycle_ = 0;  // steps until the next cycle starts (0: at this step)
  HalStatus last_;    // the backend's answer to the latest write
};

}  // namespace twistbench
