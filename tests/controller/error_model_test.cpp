#include "controller/error_model.hpp"

#include <cmath>
#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "common/unicycle.hpp"

namespace twistbench {
namespace {

using testing::MoveUnicycle;

constexpr double kD = 0.2;

ReferenceSample Ref(const Pose2& p, double v, double w) {
  ReferenceSample r;
  r.pose = p;
  r.v_mps = v;
  r.w_radps = w;
  return r;
}

// de/dt from eqs. (8)-(9) equals the finite difference of e along the true kinematics
TEST(ErrorModelTest, DerivativeMatchesFiniteDifferencesOfKinematics) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-1.0, 1.0), ang(-M_PI, M_PI), vel(-0.6, 0.6),
      rate(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Pose2 robot{pos(rng), pos(rng), ang(rng)};
    const Pose2 virt{pos(rng), pos(rng), ang(rng)};
    const double vr = vel(rng), wr = rate(rng), vd = vel(rng), wd = rate(rng);
    ErrorModel model(FormationConfig{}, kD);
    const TrackingError e0 = model.Evaluate(robot, Ref(virt, vd, wd));
    if (e0.Lh_m < 0.1) continue;  // keep 1/Lh moderate so the difference quotient is accurate
    ++checked;
    // central difference with h = 1e-5 s: truncation ~ h^2 |e'''| ~ 1e-10, rounding ~ 1e-11/h
    const double h = 1e-5;
    ErrorModel mp(FormationConfig{}, kD), mm(FormationConfig{}, kD);
    const TrackingError ep =
        mp.Evaluate(MoveUnicycle(robot, vr, wr, h), Ref(MoveUnicycle(virt, vd, wd, h), vd, wd));
    const TrackingError em =
        mm.Evaluate(MoveUnicycle(robot, vr, wr, -h), Ref(MoveUnicycle(virt, vd, wd, -h), vd, wd));
    const Eigen::Vector2d fd((ep.e(0) - em.e(0)) / (2 * h), WrapAngle(ep.e(1) - em.e(1)) / (2 * h));
    const Eigen::Vector2d model_rate = e0.A + ErrorModel::B(e0, kD) * Eigen::Vector2d(vr, wr);
    EXPECT_NEAR(fd(0), model_rate(0), 1e-6) << "trial " << trial;
    EXPECT_NEAR(fd(1), model_rate(1), 1e-6 / e0.Lh_m) << "trial " << trial;
  }
  EXPECT_GT(checked, 150);
}

// eq. (10)
TEST(ErrorModelTest, DeterminantOfBIsDOverLh) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), ang(-M_PI, M_PI);
  for (int trial = 0; trial < 100; ++trial) {
    ErrorModel model(FormationConfig{}, kD);
    const TrackingError e = model.Evaluate({pos(rng), pos(rng), ang(rng)},
                                           Ref({pos(rng), pos(rng), ang(rng)}, 0.3, 0.1));
    ASSERT_GT(e.Lh_m, 1e-6);
    EXPECT_NEAR(ErrorModel::B(e, kD).determinant(), kD / e.Lh_m, 1e-12 * (1.0 + kD / e.Lh_m));
  }
}

// the multiplied-out inverse solves B u = r
TEST(ErrorModelTest, SolveCommandInvertsB) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), ang(-M_PI, M_PI), r(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    ErrorModel model(FormationConfig{}, kD);
    const TrackingError e = model.Evaluate({pos(rng), pos(rng), ang(rng)},
                                           Ref({pos(rng), pos(rng), ang(rng)}, 0.3, 0.1));
    const Eigen::Vector2d rhs(r(rng), r(rng));
    const Twist2 u = ErrorModel::SolveCommand(e, kD, rhs(0), e.Lh_m * rhs(1));
    const Eigen::Vector2d back = ErrorModel::B(e, kD) * Eigen::Vector2d(u.v_mps, u.w_radps);
    EXPECT_NEAR(back(0), rhs(0), 1e-12);
    EXPECT_NEAR(back(1), rhs(1), 1e-12 * (1.0 + 1.0 / e.Lh_m));
  }
}

// phi_d = -135 deg sits 45 deg from the cut: a bearing just either side of +-pi must give
// nearly the same wrapped phi_e, not values 2 pi apart
TEST(ErrorModelTest, BearingErrorIsContinuousAcrossPi) {
  const FormationConfig formation;  // phi_d = -135 deg
  const Pose2 virt{0.0, 0.0, 0.0};
  auto phi_e_at = [&](double bearing_rad) {
    // place the controlled point at distance 0.3 and the given bearing behind the virtual robot
    const double px = 0.3 * std::cos(bearing_rad), py = 0.3 * std::sin(bearing_rad);
    const Pose2 robot{px - kD, py, 0.0};  // heading 0: the point is d ahead of the axle
    ErrorModel model(formation, kD);
    return model.Evaluate(robot, Ref(virt, 0.3, 0.0));
  };
  const TrackingError a = phi_e_at(M_PI - 1e-3), b = phi_e_at(-M_PI + 1e-3);
  EXPECT_NEAR(a.phi_rad, M_PI - 1e-3, 1e-9);
  EXPECT_NEAR(b.phi_rad, -M_PI + 1e-3, 1e-9);
  EXPECT_NEAR(WrapAngle(a.e(1) - b.e(1)), -2e-3, 1e-9);
  EXPECT_LE(std::abs(a.e(1)), M_PI);
  EXPECT_LE(std::abs(b.e(1)), M_PI);
  // phi - phi_d = 7 pi / 4 - 1e-3 wraps to -pi / 4 - 1e-3; the other side to -pi / 4 + 1e-3
  EXPECT_NEAR(a.e(1), -M_PI / 4 - 1e-3, 1e-9);
  EXPECT_NEAR(b.e(1), -M_PI / 4 + 1e-3, 1e-9);
}

// at Lh = 0 the bearing is undefined: phi is held and nothing becomes NaN
TEST(ErrorModelTest, ZeroDistanceHoldsBearingWithoutNaN) {
  ErrorModel model(FormationConfig{}, kD);
  const Pose2 virt{kD, 0.0, 0.0};
  // first a regular state, then the controlled point exactly on the virtual robot
  const TrackingError before = model.Evaluate({-0.3, -0.2, 0.0}, Ref(virt, 0.3, 0.1));
  const TrackingError at = model.Evaluate({0.0, 0.0, 0.0}, Ref(virt, 0.3, 0.1));
  EXPECT_EQ(at.Lh_m, 0.0);
  EXPECT_EQ(at.phi_rad, before.phi_rad);
  EXPECT_TRUE(std::isfinite(at.e(0)) && std::isfinite(at.e(1)));
  EXPECT_TRUE(std::isfinite(at.Lh_A(0)) && std::isfinite(at.Lh_A(1)));
  const Twist2 u = ErrorModel::SolveCommand(at, kD, 0.1, at.Lh_m * 0.2 - at.Lh_A(1));
  EXPECT_TRUE(std::isfinite(u.v_mps) && std::isfinite(u.w_radps));
  // a fresh model at Lh = 0 starts from phi_d
  ErrorModel fresh(FormationConfig{}, kD);
  EXPECT_DOUBLE_EQ(fresh.Evaluate({0.0, 0.0, 0.0}, Ref(virt, 0.3, 0.1)).phi_rad,
                   WrapAngle(FormationConfig{}.phi_d_rad));
}

}  // namespace
}  // namespace twistbench
