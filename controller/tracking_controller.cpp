#include "controller/tracking_controller.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "controller/check.hpp"

namespace twistbench {

TrackingController::TrackingController(const ControllerConfig& config,
                                       const FormationConfig& formation,
                                       const DriveGeometry& geometry,
                                       std::unique_ptr<ControlLaw> law)
    : config_(config),
      error_model_(formation, config.d_m),
      geometry_(geometry),
      law_(std::move(law)) {
  if (law_ == nullptr) {
    const ControlLawInfo* info = FindControlLaw(config.type);
    TB_DEMAND(info != nullptr);
    law_ = info->make(config);
  }
  TB_DEMAND(config.period_s > 0.0);
  TB_DEMAND(geometry.wheel_radius_m > 0.0 && geometry.track_m > 0.0);
  for (int i = 0; i < 2; ++i) {
    TB_DEMAND(config.ke[i] >= 0.0);
    TB_DEMAND(config.boundary_layer[i] > 0.0);
    if (config.integral_init == IntegralInit::kCancelInitialError) TB_DEMAND(config.ke[i] > 0.0);
  }
}

void TrackingController::Reset() {
  error_model_.Reset();
  started_ = false;
  integral_ = {};
  law_->Reset();
  last_command_ = {};
}

namespace {

// clamps x into [lo, hi]; true when it had to
bool ClampInto(double& x, double lo, double hi) {
  const double c = std::clamp(x, lo, hi);
  const bool clamped = c != x;
  x = c;
  return clamped;
}

// clamps the command to the limits (magnitudes, then the rates from the previous command,
// then the wheels); true when a limit was active
bool Saturate(const CommandLimits& limits, const DriveGeometry& geometry, const Twist2& last,
              double period_s, Twist2& twist, WheelSpeeds& wheels) {
  bool saturated = false;
  saturated |= ClampInto(twist.v_mps, -limits.v_max_mps, limits.v_max_mps);
  saturated |= ClampInto(twist.w_radps, -limits.w_max_radps, limits.w_max_radps);
  const double dv = limits.dv_max_mps2 * period_s;
  const double dw = limits.dw_max_radps2 * period_s;
  saturated |= ClampInto(twist.v_mps, last.v_mps - dv, last.v_mps + dv);
  saturated |= ClampInto(twist.w_radps, last.w_radps - dw, last.w_radps + dw);
  wheels = WheelSpeedsFromTwist(twist, geometry);
  // scale both wheels together so the path curvature is kept
  const double peak = std::max(std::abs(wheels.right_radps), std::abs(wheels.left_radps));
  if (peak > limits.wheel_max_radps) {
    const double scale = limits.wheel_max_radps / peak;
    wheels.right_radps *= scale;
    wheels.left_radps *= scale;
    twist = TwistFromWheelSpeeds(wheels, geometry);
    saturated = true;
  }
  return saturated;
}

}  // namespace

ControlOutput TrackingController::Update(const Pose2& robot, const ReferenceSample& reference) {
  ControlOutput out;
  out.error = error_model_.Evaluate(robot, reference);
  const Eigen::Vector2d& e = out.error.e;

  // first period: start the integral (s(0) = e(0), or s(0) = 0 when cancelling)
  if (!started_) {
    started_ = true;
    for (int i = 0; i < 2; ++i) {
      integral_[i] = (config_.integral_init == IntegralInit::kCancelInitialError)
                         ? -e(i) / config_.ke[i]
                         : 0.0;
    }
  }

  // eq. (14) and the law
  LawInput in;
  in.t_s = reference.t_s;
  in.period_s = config_.period_s;
  in.error = &out.error;
  for (int i = 0; i < 2; ++i) out.s[i] = e(i) + config_.ke[i] * integral_[i];
  in.s = out.s;
  in.integral = integral_;
  in.ke = config_.ke;
  in.d_m = config_.d_m;
  in.robot = robot;
  in.reference = reference;
  in.last_command = last_command_;
  const LawOutput law = law_->Evaluate(in);
  out.sigma = law.sigma;

  if (law_->output_kind() == LawOutputKind::kCommand) {
    out.command_unsaturated = {law.value[0], law.value[1]};
  } else {
    out.u1 = law.value;
    // eq. (11) multiplied out: r = u1 - ke e - A, with Lh * r1 computed without a division
    const double r0 = out.u1[0] - config_.ke[0] * e(0) - out.error.Lh_A(0);
    const double lh_r1 = out.error.Lh_m * (out.u1[1] - config_.ke[1] * e(1)) - out.error.Lh_A(1);
    out.command_unsaturated = ErrorModel::SolveCommand(out.error, config_.d_m, r0, lh_r1);
  }

  out.command = out.command_unsaturated;
  out.saturated =
      Saturate(config_.limits, geometry_, last_command_, config_.period_s, out.command, out.wheels);
  last_command_ = out.command;

  // forward Euler after the command; frozen while saturated (anti-windup)
  if (!out.saturated) {
    const double ts = config_.period_s;
    for (int i = 0; i < 2; ++i) integral_[i] += ts * e(i);
    law_->Commit(in);
  }
  return out;
}

}  // namespace twistbench
