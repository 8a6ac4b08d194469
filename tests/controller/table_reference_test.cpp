#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "controller/reference.hpp"

namespace twistbench {
namespace {

constexpr double kPi = std::numbers::pi;

ReferenceSample Row(double t, double x, double y, double theta, double v, double w) {
  return ReferenceSample{t, {x, y, theta}, v, w};
}

// interpolation is a few affine operations: 1e-14 allows their rounding
constexpr double kTol = 1e-14;

TEST(TableReferenceTest, InterpolatesLinearlyInTime) {
  const auto ref =
      MakeTableReference({Row(0.0, 0.0, 0.0, 0.0, 0.0, 0.0), Row(2.0, 1.0, -2.0, 1.0, 0.4, 0.2),
                          Row(3.0, 1.0, -1.0, 1.5, 0.0, -0.2)});
  const ReferenceSample s = ref->Sample(0.5);
  EXPECT_DOUBLE_EQ(s.t_s, 0.5);
  EXPECT_NEAR(s.pose.x_m, 0.25, kTol);
  EXPECT_NEAR(s.pose.y_m, -0.5, kTol);
  EXPECT_NEAR(s.pose.theta_rad, 0.25, kTol);
  EXPECT_NEAR(s.v_mps, 0.1, kTol);
  EXPECT_NEAR(s.w_radps, 0.05, kTol);
  const ReferenceSample r = ref->Sample(2.5);
  EXPECT_NEAR(r.pose.y_m, -1.5, kTol);
  EXPECT_NEAR(r.pose.theta_rad, 1.25, kTol);
  EXPECT_NEAR(r.w_radps, 0.0, kTol);
  EXPECT_DOUBLE_EQ(ref->EndTime(), 3.0);
}

TEST(TableReferenceTest, InterpolatesHeadingAcrossPiAlongShorterArc) {
  // from 3.0 rad to -3.0 rad is 2 pi - 6 = 0.283 rad counter-clockwise through pi
  const auto ref =
      MakeTableReference({Row(0.0, 0.0, 0.0, 3.0, 0.0, 0.0), Row(1.0, 0.0, 0.0, -3.0, 0.0, 0.0)});
  EXPECT_NEAR(ref->Sample(0.25).pose.theta_rad, 3.0 + 0.25 * (2.0 * kPi - 6.0), kTol);
  EXPECT_NEAR(WrapAngle(ref->Sample(0.5).pose.theta_rad - kPi), 0.0, kTol);
  EXPECT_NEAR(ref->Sample(0.75).pose.theta_rad, -3.0 - 0.25 * (2.0 * kPi - 6.0), kTol);
  for (double t = 0.0; t <= 1.0; t += 0.01) {
    const double theta = ref->Sample(t).pose.theta_rad;
    EXPECT_GT(theta, -kPi);
    EXPECT_LE(theta, kPi);
    EXPECT_GT(std::abs(theta), 3.0 - kTol);  // never swings the long way through 0
  }
}

TEST(TableReferenceTest, StandsStillAtNearestRowOutsideRange) {
  const auto ref =
      MakeTableReference({Row(1.0, 1.0, 2.0, 0.5, 0.3, 0.1), Row(2.0, 2.0, 2.0, 7.0, 0.4, -0.1)});
  const ReferenceSample before = ref->Sample(0.0);
  EXPECT_DOUBLE_EQ(before.t_s, 0.0);
  EXPECT_DOUBLE_EQ(before.pose.x_m, 1.0);
  EXPECT_DOUBLE_EQ(before.pose.y_m, 2.0);
  EXPECT_DOUBLE_EQ(before.pose.theta_rad, 0.5);
  EXPECT_DOUBLE_EQ(before.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(before.w_radps, 0.0);

  // at the last row exactly its velocities, after it at rest, the heading wrapped
  const ReferenceSample at_end = ref->Sample(2.0);
  EXPECT_DOUBLE_EQ(at_end.v_mps, 0.4);
  EXPECT_NEAR(at_end.pose.theta_rad, 7.0 - 2.0 * kPi, kTol);
  const ReferenceSample after = ref->Sample(5.0);
  EXPECT_DOUBLE_EQ(after.pose.x_m, 2.0);
  EXPECT_NEAR(after.pose.theta_rad, 7.0 - 2.0 * kPi, kTol);
  EXPECT_DOUBLE_EQ(after.v_mps, 0.0);
  EXPECT_DOUBLE_EQ(after.w_radps, 0.0);
}

TEST(TableReferenceTest, SingleRowHoldsItsPose) {
  const auto ref = MakeTableReference({Row(0.0, 3.0, 4.0, -1.0, 0.0, 0.0)});
  EXPECT_DOUBLE_EQ(ref->EndTime(), 0.0);
  EXPECT_DOUBLE_EQ(ref->Sample(0.0).pose.x_m, 3.0);
  EXPECT_DOUBLE_EQ(ref->Sample(9.0).pose.y_m, 4.0);
  EXPECT_DOUBLE_EQ(ref->Sample(9.0).pose.theta_rad, -1.0);
}

}  // namespace
}  // namespace twistbench
