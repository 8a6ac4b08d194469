#include "sim/dynamic/dynamic_robot.hpp"

#include <cmath>

#include "controller/check.hpp"

namespace twistbench {

DynamicRobot::DynamicRobot(const DriveGeometry& geometry, const std::array<double, 6>& theta,
                           const Pose2& initial_pose)
    : geometry_(geometry), theta_(theta), pose_(initial_pose) {
  TB_DEMAND(geometry.wheel_radius_m > 0.0 && geometry.track_m > 0.0);
  TB_DEMAND(theta[0] > 0.0 && theta[1] > 0.0 && theta[3] > 0.0 && theta[5] > 0.0);
  pose_.theta_rad = WrapAngle(pose_.theta_rad);
}

Twist2 DynamicRobot::Derivative(const std::array<double, 6>& th, const Twist2& at,
                                const Twist2& command) {
  const double v = at.v_mps, w = at.w_radps;
  return {(th[2] * w * w - th[3] * v + command.v_mps) / th[0],
          (-th[4] * v * w - th[5] * w + command.w_radps) / th[1]};
}

void DynamicRobot::Step(double dt_s) {
  // classical Runge-Kutta on (v, w), the command held over the step
  const auto f = [&](const Twist2& x) { return Derivative(theta_, x, command_); };
  const auto add = [](const Twist2& x, const Twist2& d, double h) {
    return Twist2{x.v_mps + h * d.v_mps, x.w_radps + h * d.w_radps};
  };
  const Twist2 x0 = twist_;
  const Twist2 k1 = f(x0);
  const Twist2 k2 = f(add(x0, k1, 0.5 * dt_s));
  const Twist2 k3 = f(add(x0, k2, 0.5 * dt_s));
  const Twist2 k4 = f(add(x0, k3, dt_s));
  twist_ = {
      x0.v_mps + dt_s / 6.0 * (k1.v_mps + 2.0 * k2.v_mps + 2.0 * k3.v_mps + k4.v_mps),
      x0.w_radps + dt_s / 6.0 * (k1.w_radps + 2.0 * k2.w_radps + 2.0 * k3.w_radps + k4.w_radps)};
  // the pose along the arc of the step's mean twist (the trapezoid of v and w)
  const double v = 0.5 * (x0.v_mps + twist_.v_mps);
  const double w = 0.5 * (x0.w_radps + twist_.w_radps);
  const double dth = w * dt_s;
  MoveAlongArc(pose_, v, w, dt_s, arc_);
  heading_unwrapped_rad_ += dth;
  const WheelSpeeds mean = WheelSpeedsFromTwist({v, w}, geometry_);
  wheel_angle_rad_[0] += mean.right_radps * dt_s;
  wheel_angle_rad_[1] += mean.left_radps * dt_s;
}

HalStatus DynamicRobot::DoDeactivate() {
  command_ = {};
  return HalStatus::Ok();
}

HalStatus DynamicRobot::DoRead(double t_s, SensorState& s) {
  // ideal sensors, as the kinematic robot's
  ReadIdealSensors(t_s, WheelSpeedsFromTwist(twist_, geometry_), twist_.w_radps,
                   heading_unwrapped_rad_, pose_, wheel_angle_rad_, s);
  return HalStatus::Ok();
}

HalStatus DynamicRobot::DoWrite(double /*t_s*/, const WheelSpeeds& command) {
  if (!std::isfinite(command.right_radps) || !std::isfinite(command.left_radps)) {
    return HalStatus::Error("write: non-finite wheel command");
  }
  command_ = TwistFromWheelSpeeds(command, geometry_);
  return HalStatus::Ok();
}

}  // namespace twistbench
