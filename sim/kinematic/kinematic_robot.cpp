#include "sim/kinematic/kinematic_robot.hpp"

#include <cmath>

#include "controller/check.hpp"

namespace twistbench {

KinematicRobot::KinematicRobot(const DriveGeometry& geometry, const Pose2& initial_pose)
    : geometry_(geometry), pose_(initial_pose) {
  TB_DEMAND(geometry.wheel_radius_m > 0.0 && geometry.track_m > 0.0);
  pose_.theta_rad = WrapAngle(pose_.theta_rad);
}

void KinematicRobot::Step(double dt_s) {
  // exact integration of eq. (1) for a twist held over the step: an arc, or a line
  const double dth = twist_.w_radps * dt_s;
  MoveAlongArc(pose_, twist_.v_mps, twist_.w_radps, dt_s, arc_);
  heading_unwrapped_rad_ += dth;
  wheel_angle_rad_[0] += wheels_.right_radps * dt_s;
  wheel_angle_rad_[1] += wheels_.left_radps * dt_s;
}

HalStatus KinematicRobot::DoDeactivate() {
  wheels_ = {};
  twist_ = {};
  return HalStatus::Ok();
}

HalStatus KinematicRobot::DoRead(double t_s, SensorState& s) {
  // ideal encoders: no quantisation on this backend
  ReadIdealSensors(t_s, wheels_, twist_.w_radps, heading_unwrapped_rad_, pose_, wheel_angle_rad_,
                   s);
  return HalStatus::Ok();
}

HalStatus KinematicRobot::DoWrite(double /*t_s*/, const WheelSpeeds& command) {
  if (!std::isfinite(command.right_radps) || !std::isfinite(command.left_radps)) {
    return HalStatus::Error("write: non-finite wheel command");
  }
  wheels_ = command;
  twist_ = TwistFromWheelSpeeds(wheels_, geometry_);
  return HalStatus::Ok();
}

}  // namespace twistbench
