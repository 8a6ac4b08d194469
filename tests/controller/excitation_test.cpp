// The multisine excitation: inside its bounds, the sum of its sines, at rest before its start.
#include "controller/excitation.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace twistbench {
namespace {

MultisineSpec Spec() {
  MultisineSpec s;
  s.v_mean_mps = 0.2;
  s.v_amplitude_mps = 0.08;
  s.w_mean_radps = -0.1;
  s.w_amplitude_radps = 0.4;
  s.frequencies_hz = {0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5};
  s.start_s = 2.0;
  return s;
}

TEST(ExcitationTest, StaysWithinItsBoundsAndIsTheSumOfItsSines) {
  const MultisineSpec s = Spec();
  double v_lo = 1e9, v_hi = -1e9;
  for (int i = 0; i <= 100000; ++i) {
    const double t = 2.0 + 1e-3 * i;
    const Twist2 c = MultisineAt(s, t);
    v_lo = std::min(v_lo, c.v_mps);
    v_hi = std::max(v_hi, c.v_mps);
    EXPECT_LE(std::abs(c.v_mps - 0.2), 0.08 + 1e-15);
    EXPECT_LE(std::abs(c.w_radps + 0.1), 0.4 + 1e-15);
  }
  // Schroeder's phases spread the peaks: the signal reaches well into its bounds, not far past
  // half of them as equal phases would at most times
  EXPECT_GT(v_hi - v_lo, 0.08);
  // at a time, by hand: the v channel's first two sines
  MultisineSpec two = s;
  two.frequencies_hz = {0.1, 0.3};
  const double t = 3.7, u = t - 2.0, pi = std::numbers::pi;
  const double v = 0.2 + 0.08 / 2 * (std::sin(2 * pi * 0.1 * u) + std::sin(2 * pi * 0.3 * u - pi));
  EXPECT_NEAR(MultisineAt(two, t).v_mps, v, 1e-15);
  // w takes the phases in the reverse order
  const double w = -0.1 + 0.4 / 2 * (std::sin(2 * pi * 0.1 * u - pi) + std::sin(2 * pi * 0.3 * u));
  EXPECT_NEAR(MultisineAt(two, t).w_radps, w, 1e-15);
}

TEST(ExcitationTest, AtRestBeforeItsStartThenAStepOntoTheSignal) {
  const MultisineSpec s = Spec();
  EXPECT_EQ(MultisineAt(s, 1.999).v_mps, 0.0);
  EXPECT_EQ(MultisineAt(s, 0.0).w_radps, 0.0);
  const std::vector<VelocityKnot> knots = MultisineKnots(s, 10.0, 0.01);
  ASSERT_FALSE(knots.empty());
  EXPECT_EQ(knots.front().t_s, 0.0);
  EXPECT_NEAR(knots.back().t_s, 10.0, 1e-12);
  int at_start = 0;
  for (std::size_t i = 1; i < knots.size(); ++i) {
    EXPECT_GE(knots[i].t_s, knots[i - 1].t_s);
    if (knots[i].t_s == 2.0) ++at_start;
    if (knots[i].t_s < 2.0) {
      EXPECT_EQ(knots[i].v_mps, 0.0);
    }
    if (knots[i].t_s > 2.0) {
      EXPECT_EQ(knots[i].v_mps, MultisineAt(s, knots[i].t_s).v_mps);
    }
  }
  EXPECT_EQ(at_start, 2);  // the step: at rest, then the signal, both at start_s
  // a reference made of them gives the signal at the periods
  const auto ref = MakeVelocityProfile({}, knots);
  EXPECT_NEAR(ref->Sample(5.0).v_mps, MultisineAt(s, 5.0).v_mps, 1e-9);
}

}  // namespace
}  // namespace twistbench
