#pragma once
/// Plain value types shared by the controller library and everything above it.
/// SI units and radians throughout; frames: W is the world (ground) frame.

#include <cmath>
#include <limits>
#include <numbers>

#include "controller/schema_field.hpp"

namespace twistbench {

/// Planar pose of a robot frame in the world frame W.
struct Pose2 {
  double x_m = 0.0;        ///< x of the frame origin in W
  double y_m = 0.0;        ///< y of the frame origin in W
  double theta_rad = 0.0;  ///< heading, angle from W's x axis to the robot's x axis

  template <typename Archive>
  void Serialize(Archive& a);  // below DegToRad
};

/// State of the virtual (reference) robot at one instant, consistent with eq. (2).
struct ReferenceSample {
  double t_s = 0.0;      ///< time of the sample
  Pose2 pose;            ///< q_d(t): pose of the virtual robot in W
  double v_mps = 0.0;    ///< v_d(t): linear velocity of the virtual robot
  double w_radps = 0.0;  ///< w_d(t): angular velocity of the virtual robot
};

/// Body velocity of a unicycle.
struct Twist2 {
  double v_mps = 0.0;    ///< forward velocity
  double w_radps = 0.0;  ///< yaw rate
};

/// Angular speeds of the two drive wheels, positive forward.
struct WheelSpeeds {
  double right_radps = 0.0;
  double left_radps = 0.0;
};

/// Geometry the drive kinematics need (eq. 18 with the full track).
struct DriveGeometry {
  double wheel_radius_m = 0.0975;  ///< R
  double track_m = 0.33;           ///< L, wheel centre to wheel centre (not the half-track)
};

/// Wheel speeds of eq. (18) with the full track L: omega_R,L = (v +- w L / 2) / R.
/// (The paper prints L / R, which is right only if L is the half-track.)
inline WheelSpeeds WheelSpeedsFromTwist(const Twist2& twist, const DriveGeometry& geometry) {
  const double half_track = 0.5 * geometry.track_m;
  return WheelSpeeds{(twist.v_mps + twist.w_radps * half_track) / geometry.wheel_radius_m,
                     (twist.v_mps - twist.w_radps * half_track) / geometry.wheel_radius_m};
}

/// Inverse of WheelSpeedsFromTwist.
inline Twist2 TwistFromWheelSpeeds(const WheelSpeeds& wheels, const DriveGeometry& geometry) {
  const double r = geometry.wheel_radius_m;
  return Twist2{0.5 * r * (wheels.right_radps + wheels.left_radps),
                r * (wheels.right_radps - wheels.left_radps) / geometry.track_m};
}

/// Degrees to radians.
constexpr double DegToRad(double deg) { return deg * std::numbers::pi / 180.0; }
/// Radians to degrees.
constexpr double RadToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

template <typename Archive>
void Pose2::Serialize(Archive& a) {
  using schema::F, schema::Written;
  a.Visit(F(x_m, {.key = "x_m", .unit = "m"}));
  a.Visit(F(y_m, {.key = "y_m", .unit = "m"}));
  a.Visit(F(theta_rad, {.key = "theta_deg", .unit = "deg", .written = Written::kDegrees}));
}

/// Wraps an angle to (-pi, pi].
inline double WrapAngle(double a_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  // within (-pi, pi] std::remainder returns its argument exactly: the same bits, without its
  // cost (it was 15 % of the kinematic robot's step)
  if (a_rad > -std::numbers::pi && a_rad <= std::numbers::pi) return a_rad;
  double r = std::remainder(a_rad, kTwoPi);  // in [-pi, pi]
  if (r <= -std::numbers::pi) r += kTwoPi;
  return r;
}

/// The sine and cosine of the heading an arc ended at, for the next arc to start from: the same
/// bits as computing them again, for one sincos a step instead of two.
struct ArcCache {
  double theta_rad = std::numeric_limits<double>::quiet_NaN();  ///< NaN: nothing cached
  double sin = 0.0, cos = 0.0;
};

/// The unicycle of eq. (1) moved for dt at a held twist (v, w): exactly, along its arc (a line
/// when w dt is below 1e-9 rad, by the second-order expansion of the arc, exact to ~1e-18).
/// `cache` holds the end heading's sine and cosine between calls on the same pose.
inline void MoveAlongArc(Pose2& pose, double v_mps, double w_radps, double dt_s, ArcCache& cache) {
  const double th0 = pose.theta_rad;
  const double dth = w_radps * dt_s;
  if (std::abs(dth) < 1e-9) {
    const double thm = th0 + 0.5 * dth;
    pose.x_m += v_mps * dt_s * std::cos(thm);
    pose.y_m += v_mps * dt_s * std::sin(thm);
    pose.theta_rad = WrapAngle(th0 + dth);
    return;
  }
  // the cache is bit-exact: it holds sin and cos of exactly th0, or it is not used
  const bool cached = cache.theta_rad == th0;
  const double s0 = cached ? cache.sin : std::sin(th0);
  const double c0 = cached ? cache.cos : std::cos(th0);
  const double th1 = th0 + dth;
  const double s1 = std::sin(th1), c1 = std::cos(th1);
  const double r = v_mps / w_radps;
  pose.x_m += r * (s1 - s0);
  pose.y_m += -r * (c1 - c0);
  pose.theta_rad = WrapAngle(th1);
  cache = {th1, s1, c1};  // a wrapped heading differs from th1 and misses next time
}

/// MoveAlongArc without a cache between calls.
inline void MoveAlongArc(Pose2& pose, double v_mps, double w_radps, double dt_s) {
  ArcCache none;
  MoveAlongArc(pose, v_mps, w_radps, dt_s, none);
}

/// sign with sign(0) = 0 (the paper's switching functions need it).
constexpr double Sign(double x) { return (x > 0.0) ? 1.0 : ((x < 0.0) ? -1.0 : 0.0); }

}  // namespace twistbench
