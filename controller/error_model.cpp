#include "controller/error_model.hpp"

#include <cmath>

#include "controller/check.hpp"

namespace twistbench {

ErrorModel::ErrorModel(const FormationConfig& formation, double d_m)
    : formation_(formation), d_m_(d_m) {
  TB_DEMAND(d_m > 0.0);
  TB_DEMAND(formation.Lh_d_m >= 0.0);
}

void ErrorModel::Reset() {
  has_phi_ = false;
  last_phi_rad_ = 0.0;
}

TrackingError ErrorModel::Evaluate(const Pose2& robot, const ReferenceSample& reference) {
  TrackingError out;
  const double th_r = robot.theta_rad;
  const double th_d = reference.pose.theta_rad;
  const double vd = reference.v_mps;
  const double wd = reference.w_radps;

  // eq. (3): vector from the controlled point (d ahead of the axle) to the virtual robot
  out.Lx_m = reference.pose.x_m - robot.x_m - d_m_ * std::cos(th_r);
  out.Ly_m = reference.pose.y_m - robot.y_m - d_m_ * std::sin(th_r);
  out.theta_e_rad = WrapAngle(th_d - th_r);

  // eq. (4); the bearing is undefined at Lh = 0: hold the last one (phi_d before any)
  out.Lh_m = std::hypot(out.Lx_m, out.Ly_m);
  if (out.Lh_m > kMinLh_m) {
    last_phi_rad_ = WrapAngle(std::atan2(out.Ly_m, out.Lx_m) - th_d + std::numbers::pi);
    has_phi_ = true;
  } else if (!has_phi_) {
    last_phi_rad_ = WrapAngle(formation_.phi_d_rad);
    has_phi_ = true;
  }
  out.phi_rad = last_phi_rad_;
  out.gamma_rad = out.theta_e_rad + out.phi_rad;

  // errors, phi_e wrapped before it enters s and the integral
  out.e(0) = out.Lh_m - formation_.Lh_d_m;
  out.e(1) = WrapAngle(out.phi_rad - formation_.phi_d_rad);

  // eq. (9): A, and Lh * A1 which stays finite at Lh -> 0
  const double lh_a1 = vd * std::sin(out.phi_rad) - out.Lh_m * wd;
  out.A(0) = -vd * std::cos(out.phi_rad);
  out.A(1) = lh_a1 / out.Lh_m;
  out.Lh_A(0) = out.A(0);
  out.Lh_A(1) = lh_a1;
  return out;
}

Eigen::Matrix2d ErrorModel::B(const TrackingError& error, double d_m) {
  const double c = std::cos(error.gamma_rad);
  const double s = std::sin(error.gamma_rad);
  Eigen::Matrix2d b;
  b << c, d_m * s, -s / error.Lh_m, d_m * c / error.Lh_m;
  return b;
}

Twist2 ErrorModel::SolveCommand(const TrackingError& error, double d_m, double r0, double Lh_r1) {
  // B^-1 = [[cos g, -Lh sin g], [sin g / d, Lh cos g / d]] applied to [r0, r1]
  const double c = std::cos(error.gamma_rad);
  const double s = std::sin(error.gamma_rad);
  Twist2 u;
  u.v_mps = c * r0 - s * Lh_r1;
  u.w_radps = (s * r0 + c * Lh_r1) / d_m;
  return u;
}

}  // namespace twistbench
