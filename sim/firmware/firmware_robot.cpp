#include "sim/firmware/firmware_robot.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "controller/check.hpp"

namespace twistbench {

FirmwareRobot::FirmwareRobot(RobotHardware& robot, SimulatedPlant& plant,
                             const FirmwareLimits& limits, const DriveGeometry& geometry,
                             double dt_s)
    : robot_(robot),
      plant_(plant),
      firmware_(limits, geometry),
      dt_s_(dt_s),
      steps_per_cycle_(std::max(1, static_cast<int>(std::lround(limits.cycle_s / dt_s)))) {
  TB_DEMAND(dt_s > 0.0);
}

HalStatus FirmwareRobot::DoActivate() {
  firmware_.Stop(true);
  steps_ = 0;
  to_cycle_ = 0;
  return robot_.Activate();
}

HalStatus FirmwareRobot::DoDeactivate() {
  firmware_.Stop(true);
  return robot_.Deactivate();
}

HalStatus FirmwareRobot::DoWrite(double /*t_s*/, const WheelSpeeds& command) {
  if (!std::isfinite(command.right_radps) || !std::isfinite(command.left_radps)) {
    return HalStatus::Error("write: non-finite wheel command");
  }
  firmware_.SetWheels(command);
  return last_;
}

void FirmwareRobot::Step(double dt_s) {
  // a firmware cycle starts: the ramps advance and the wheels get the new set-points
  // (a countdown, not steps_ % steps_per_cycle_: a 64-bit division a step was a tenth of the
  // kinematic robot's step)
  if (to_cycle_ == 0) {
    to_cycle_ = steps_per_cycle_;
    firmware_.Update(dt_s_ * steps_per_cycle_);
    HalStatus st = robot_.Write(static_cast<double>(steps_) * dt_s_, firmware_.Wheels());
    if (!st.ok || !last_.ok) last_ = std::move(st);
  }
  --to_cycle_;
  plant_.Step(dt_s);
  ++steps_;
}

}  // namespace twistbench
