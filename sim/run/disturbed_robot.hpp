#pragma once
/// A robot seen through its disturbances: wraps any backend behind the same HAL and applies the
/// scenario's command-path and sensor-path disturbances (command delay and jitter, dropped
/// commands, velocity input, encoder noise and slip, odometry noise, gyro bias and drift)
/// through their kinds' hooks (sim/disturbances/disturbance_kind.hpp); it names no type. Physics
/// disturbances are applied by the Bullet robot itself. With no disturbances it passes
/// everything through unchanged.

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "sim/disturbances/disturbance_kind.hpp"
#include "sim/hal/robot_hardware.hpp"
#include "sim/scenario/disturbance.hpp"

namespace twistbench {

class DisturbedRobot final : public RobotHardware, public SimulatedPlant {
 public:
  /// `robot` and `plant` are the same backend seen both ways; they must outlive this object.
  /// `specs` are the scenario's disturbances (physics-only entries are skipped here);
  /// `geometry` converts between wheel speeds and (v, w) for the velocity input.
  DisturbedRobot(RobotHardware& robot, SimulatedPlant& plant, std::vector<DisturbanceSpec> specs,
                 const DriveGeometry& geometry, double period_s, double dt_s, std::uint64_t seed);

  void Step(double dt_s) override;
  Pose2 GroundTruthPose() const override { return plant_.GroundTruthPose(); }
  Twist2 GroundTruthTwist() const override { return plant_.GroundTruthTwist(); }
  PlantTelemetry Telemetry() const override { return plant_.Telemetry(); }
  double WallClockSpeed() const override { return robot_.WallClockSpeed(); }

 protected:
  HalStatus DoConfigure() override { return robot_.Configure(); }
  HalStatus DoActivate() override { return robot_.Activate(); }
  HalStatus DoDeactivate() override { return robot_.Deactivate(); }
  HalStatus DoRead(double t_s, SensorState& out) override;
  HalStatus DoWrite(double t_s, const WheelSpeeds& command) override;

 private:
  struct Pending {
    double release_s;
    WheelSpeeds command;
  };
  struct Entry {
    DisturbanceSpec spec;
    const DisturbanceKind* kind;  // its hooks (sim/disturbances/disturbance_kind.hpp)
    std::mt19937_64 rng;
  };
  // sends the command the robot should hold now (with the velocity input added)
  HalStatus Forward();
  double Now() const { return static_cast<double>(steps_) * dt_s_; }

  RobotHardware& robot_;
  SimulatedPlant& plant_;
  std::vector<Entry> entries_;
  DriveGeometry geometry_;
  double period_s_;
  double dt_s_;
  long steps_ = 0;
  bool has_velocity_input_ = false;
  std::deque<Pending> queue_;  // delayed commands, in release order
  WheelSpeeds held_;           // the command the robot acts on (before the velocity input)
  std::array<std::int64_t, 2> last_in_ticks_{};  // backend ticks at the previous read
  std::array<double, 2> counted_ticks_{};        // ticks after slip
  bool has_read_ = false;
  double gyro_extra_rad_ = 0.0;  // integrated bias and drift
};

}  // namespace twistbench
