#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "controller/reference.hpp"

namespace twistbench {
namespace {

constexpr double kPi = std::numbers::pi;

// a constant twist is a circle of radius v / w, integrated in closed form step by step: only
// round-off accumulates, ~1e-16 m per table step over ~2000 steps, so 1e-11 m is generous
TEST(VelocityProfileTest, ConstantTwistTracesCircleOfRadiusVOverW) {
  const Pose2 start{1.0, -2.0, 0.3};
  const double v = 0.4;
  const double w = 0.5;
  const auto ref = MakeVelocityProfile(start, {{0.0, v, w}, {20.0, v, w}});
  for (double t = 0.0; t <= 30.0; t += 0.37) {
    const ReferenceSample s = ref->Sample(t);
    const double r = v / w;
    EXPECT_NEAR(s.pose.x_m,
                start.x_m + r * (std::sin(start.theta_rad + w * t) - std::sin(start.theta_rad)),
                1e-11)
        << t;
    EXPECT_NEAR(s.pose.y_m,
                start.y_m - r * (std::cos(start.theta_rad + w * t) - std::cos(start.theta_rad)),
                1e-11)
        << t;
    EXPECT_NEAR(WrapAngle(s.pose.theta_rad - (start.theta_rad + w * t)), 0.0, 1e-12) << t;
    EXPECT_GT(s.pose.theta_rad, -kPi);
    EXPECT_LE(s.pose.theta_rad, kPi);
    EXPECT_DOUBLE_EQ(s.v_mps, v);
    EXPECT_DOUBLE_EQ(s.w_radps, w);
  }
}

// ramps in v and w against a fine RK4 integration in the test: RK4 with h = 1e-3 s has a
// global error ~ h^4 |d5 x / dt5| T ~ 1e-12 m, the profile's quadrature is exact to round-off,
// so 1e-9 m bounds both
TEST(VelocityProfileTest, RampsMatchFineRungeKuttaIntegration) {
  const std::vector<VelocityKnot> knots = {{0.0, 0.1, -0.5}, {3.0, 0.6, 1.2}, {5.0, 0.2, 0.0}};
  const auto ref = MakeVelocityProfile({}, knots);

  const auto twist = [&](double t, double& v, double& w) {
    const VelocityKnot& a = (t < 3.0) ? knots[0] : knots[1];
    const VelocityKnot& b = (t < 3.0) ? knots[1] : knots[2];
    const double f = (t - a.t_s) / (b.t_s - a.t_s);
    v = a.v_mps + f * (b.v_mps - a.v_mps);
    w = a.w_radps + f * (b.w_radps - a.w_radps);
  };
  const auto rate = [&](double t, const double q[3], double dq[3]) {
    double v = 0.0;
    double w = 0.0;
    twist(t, v, w);
    dq[0] = v * std::cos(q[2]);
    dq[1] = v * std::sin(q[2]);
    dq[2] = w;
  };

  double q[3] = {0.0, 0.0, 0.0};
  const double h = 1e-3;
  for (int step = 0; step < 5000; ++step) {
    const double t = step * h;
    double k1[3], k2[3], k3[3], k4[3], tmp[3];
    rate(t, q, k1);
    for (int i = 0; i < 3; ++i) tmp[i] = q[i] + 0.5 * h * k1[i];
    rate(t + 0.5 * h, tmp, k2);
    for (int i = 0; i < 3; ++i) tmp[i] = q[i] + 0.5 * h * k2[i];
    rate(t + 0.5 * h, tmp, k3);
    for (int i = 0; i < 3; ++i) tmp[i] = q[i] + h * k3[i];
    rate(t + h, tmp, k4);
    for (int i = 0; i < 3; ++i) q[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    if ((step + 1) % 250 == 0) {
      const ReferenceSample s = ref->Sample(t + h);
      EXPECT_NEAR(s.pose.x_m, q[0], 1e-9) << t + h;
      EXPECT_NEAR(s.pose.y_m, q[1], 1e-9) << t + h;
      EXPECT_NEAR(WrapAngle(s.pose.theta_rad - q[2]), 0.0, 1e-9) << t + h;
    }
  }
}

TEST(VelocityProfileTest, InterpolatesLinearlyBetweenKnots) {
  const auto ref = MakeVelocityProfile({}, {{0.0, 0.0, 0.0}, {2.0, 1.0, -1.0}, {4.0, 0.5, 0.5}});
  // affine in time: exact up to one rounding
  EXPECT_NEAR(ref->Sample(0.5).v_mps, 0.25, 1e-15);
  EXPECT_NEAR(ref->Sample(0.5).w_radps, -0.25, 1e-15);
  EXPECT_NEAR(ref->Sample(2.0).v_mps, 1.0, 1e-15);
  EXPECT_NEAR(ref->Sample(3.0).v_mps, 0.75, 1e-15);
  EXPECT_NEAR(ref->Sample(3.0).w_radps, -0.25, 1e-15);
  EXPECT_DOUBLE_EQ(ref->EndTime(), 4.0);
}

TEST(VelocityProfileTest, RepeatedKnotTimeMakesStep) {
  const auto ref =
      MakeVelocityProfile({}, {{0.0, 0.2, 0.0}, {2.0, 0.2, 0.0}, {2.0, 0.5, 0.3}, {4.0, 0.5, 0.3}});
  EXPECT_DOUBLE_EQ(ref->Sample(1.999).v_mps, 0.2);
  EXPECT_DOUBLE_EQ(ref->Sample(1.999).w_radps, 0.0);
  // the value after the step holds from the step time on
  EXPECT_DOUBLE_EQ(ref->Sample(2.0).v_mps, 0.5);
  EXPECT_DOUBLE_EQ(ref->Sample(2.0).w_radps, 0.3);
  EXPECT_DOUBLE_EQ(ref->Sample(3.0).v_mps, 0.5);

  // the pose stays continuous across the step: it moves at most v * 2e-9 s
  const ReferenceSample before = ref->Sample(2.0 - 1e-9);
  const ReferenceSample after = ref->Sample(2.0 + 1e-9);
  EXPECT_NEAR(after.pose.x_m, before.pose.x_m, 1e-9);
  EXPECT_NEAR(after.pose.y_m, before.pose.y_m, 1e-9);
  EXPECT_NEAR(ref->Sample(2.0).pose.x_m, 0.4, 1e-12);  // 0.2 m/s for 2 s straight ahead
}

TEST(VelocityProfileTest, HoldsLastTwistAfterLastKnot) {
  const auto ref = MakeVelocityProfile({}, {{0.0, 0.0, 0.0}, {1.0, 0.3, 0.2}});
  const ReferenceSample end = ref->Sample(1.0);
  const ReferenceSample later = ref->Sample(11.0);
  EXPECT_DOUBLE_EQ(later.v_mps, 0.3);
  EXPECT_DOUBLE_EQ(later.w_radps, 0.2);
  // constant twist from the end pose: an arc of radius 1.5 m, closed form (round-off only)
  const double r = 0.3 / 0.2;
  const double th = end.pose.theta_rad;
  EXPECT_NEAR(later.pose.x_m, end.pose.x_m + r * (std::sin(th + 2.0) - std::sin(th)), 1e-12);
  EXPECT_NEAR(later.pose.y_m, end.pose.y_m - r * (std::cos(th + 2.0) - std::cos(th)), 1e-12);
}

TEST(VelocityProfileTest, SingleKnotIsConstantTwistFromStart) {
  const auto ref = MakeVelocityProfile({0.0, 0.0, kPi / 2.0}, {{0.0, 0.5, 0.0}});
  EXPECT_DOUBLE_EQ(ref->EndTime(), 0.0);
  const ReferenceSample s = ref->Sample(4.0);
  EXPECT_NEAR(s.pose.x_m, 0.0, 1e-12);
  EXPECT_NEAR(s.pose.y_m, 2.0, 1e-12);
}

// x' = v cos(theta), y' = v sin(theta), theta' = w by central differences with h = 1e-5 s:
// truncation h^2/6 |x'''| < 1e-10 for these rates, round-off 1e-16 * 10 m / h = 1e-10, so 1e-8
// (times are kept 2h away from the knots, where the second derivative jumps)
TEST(VelocityProfileTest, SamplesSatisfyUnicycleKinematics) {
  const auto ref = MakeVelocityProfile(
      {0.5, 0.5, 3.0}, {{0.0, 0.0, 0.0}, {2.0, 0.5, 1.5}, {6.0, 0.3, -2.0}, {9.0, 0.6, 0.8}});
  const double h = 1e-5;
  for (double t = 0.013; t < 12.0; t += 0.0991) {
    const ReferenceSample s = ref->Sample(t);
    const ReferenceSample a = ref->Sample(t - h);
    const ReferenceSample b = ref->Sample(t + h);
    EXPECT_NEAR((b.pose.x_m - a.pose.x_m) / (2.0 * h), s.v_mps * std::cos(s.pose.theta_rad), 1e-8);
    EXPECT_NEAR((b.pose.y_m - a.pose.y_m) / (2.0 * h), s.v_mps * std::sin(s.pose.theta_rad), 1e-8);
    EXPECT_NEAR(WrapAngle(b.pose.theta_rad - a.pose.theta_rad) / (2.0 * h), s.w_radps, 1e-8);
    EXPECT_GT(s.pose.theta_rad, -kPi);
    EXPECT_LE(s.pose.theta_rad, kPi);
  }
}

}  // namespace
}  // namespace twistbench
