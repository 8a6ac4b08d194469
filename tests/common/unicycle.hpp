#pragma once
// Test helpers: exact unicycle motion and simple closed-form references, so controller tests
// need neither the planner nor a backend.

#include <cmath>

#include "controller/reference.hpp"
#include "controller/types.hpp"

namespace twistbench::testing {

/// Pose after moving with constant (v, w) for dt (exact arc, dt may be negative).
inline Pose2 MoveUnicycle(const Pose2& p, double v, double w, double dt) {
  Pose2 q = p;
  if (std::abs(w * dt) < 1e-12) {
    q.x_m += v * dt * std::cos(p.theta_rad);
    q.y_m += v * dt * std::sin(p.theta_rad);
  } else {
    q.x_m += v / w * (std::sin(p.theta_rad + w * dt) - std::sin(p.theta_rad));
    q.y_m -= v / w * (std::cos(p.theta_rad + w * dt) - std::cos(p.theta_rad));
  }
  q.theta_rad = p.theta_rad + w * dt;
  return q;
}

/// Virtual robot moving with constant (v, w) from `start`, in closed form.
class ConstantTwistReference final : public Reference {
 public:
  ConstantTwistReference(const Pose2& start, double v, double w) : start_(start), v_(v), w_(w) {}
  ReferenceSample Sample(double t_s) const override {
    ReferenceSample s;
    s.t_s = t_s;
    s.pose = MoveUnicycle(start_, v_, w_, t_s);
    s.pose.theta_rad = WrapAngle(s.pose.theta_rad);
    s.v_mps = v_;
    s.w_radps = w_;
    return s;
  }
  double EndTime() const override { return INFINITY; }

 private:
  Pose2 start_;
  double v_, w_;
};

}  // namespace twistbench::testing
