#include "controller/waypoint_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "controller/reference.hpp"

namespace twistbench {
namespace {

constexpr double kPi = std::numbers::pi;

PlannerLimits Limits() {
  PlannerLimits limits;
  limits.v_max_mps = 0.5;
  limits.a_max_mps2 = 0.3;
  limits.w_max_radps = 1.0;
  return limits;
}

// a 90-degree corner at (2, 0) with waypoints every 0.5 m along both legs, as road-axis points
// would come: the spline hugs the legs and turns within ~0.1 m of the corner
std::vector<Eigen::Vector2d> DenseCorner() {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i <= 4; ++i) points.emplace_back(0.5 * i, 0.0);
  for (int i = 1; i <= 4; ++i) points.emplace_back(2.0, 0.5 * i);
  return points;
}

// the planner's preconditions as a check: the first problem, by key and point, or nothing
TEST(WaypointPlannerTest, CheckPlannerInputNamesTheFirstProblem) {
  const PlannerLimits limits;
  const std::vector<Eigen::Vector2d> fine = {{0, 0}, {3, 0}, {4, 2.5}};
  EXPECT_FALSE(CheckPlannerInput(fine, limits));
  const auto problem = [&](std::vector<Eigen::Vector2d> points, PlannerLimits l) {
    const auto p = CheckPlannerInput(points, l);
    std::string where = p ? p->key : "";
    if (p && p->index) where.append("[").append(std::to_string(*p->index)).append("]");
    return where;
  };
  EXPECT_EQ(problem({{0, 0}}, limits), "waypoints_m");
  EXPECT_EQ(problem({{0, 0}, {1e-200, 0}, {3, 0}}, limits), "waypoints_m[1]");
  EXPECT_EQ(problem({{0, 0}, {3, 0}, {3.0005, 0}}, limits), "waypoints_m[2]");
  EXPECT_EQ(problem({{0, 0}, {NAN, 0}}, limits), "waypoints_m[1]");
  EXPECT_EQ(problem({{0, 0}, {2e6, 0}}, limits), "waypoints_m[1]");
  PlannerLimits l = limits;
  l.v_max_mps = INFINITY;
  EXPECT_EQ(problem(fine, l), "v_max_mps");
  l = limits;
  l.alpha_max_radps2 = NAN;
  EXPECT_EQ(problem(fine, l), "alpha_max_radps2");
  l = limits;
  l.leg_spacing_m = 1e-4;
  EXPECT_EQ(problem(fine, l), "leg_spacing_m");
  // a positive limit below the floor (the fuzzer's denormal v_max gave a plan of infinite
  // times), and the floor itself, which plans to finite times
  l = limits;
  l.v_max_mps = 4.2e-309;
  EXPECT_EQ(problem(fine, l), "v_max_mps");
  l = limits;
  l.w_max_radps = 0.5 * kMinPlannerLimit;
  EXPECT_EQ(problem(fine, l), "w_max_radps");
  l = limits;
  l.a_max_mps2 = kMinPlannerLimit;
  l.v_max_mps = kMinPlannerLimit;
  EXPECT_EQ(problem(fine, l), "");
  const WaypointPlan slow = ComputeWaypointPlan(fine, l);
  ASSERT_FALSE(slow.t_s.empty());
  EXPECT_TRUE(std::isfinite(slow.t_s.back())) << slow.t_s.back();
  l = limits;
  l.ds_m = 1e-4;  // 6.8 m over 0.1 mm: 68,000 samples, a plan may have 500,000
  EXPECT_EQ(problem(fine, l), "");
  EXPECT_EQ(problem({{0, 0}, {100, 0}}, l), "ds_m");
}

TEST(WaypointPlannerTest, StraightPathIsTrapezoidOfClosedFormTime) {
  const double heading = 0.7;
  const double distance = 3.0;
  const Eigen::Vector2d start(1.0, 1.0);
  const Eigen::Vector2d goal =
      start + distance * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  PlannerLimits limits = Limits();
  limits.leg_spacing_m = std::numeric_limits<double>::infinity();  // two knots: an exact line
  const auto ref = PlanWaypoints({start, goal}, limits);

  // accelerate at a_max to v_max, cruise, brake: T = d / v + v / a (d >= v^2 / a here)
  const double v = limits.v_max_mps;
  const double a = limits.a_max_mps2;
  const double closed_form = distance / v + v / a;
  // the discrete profile is exact except in the two intervals where the speed reaches and
  // leaves v_max; each costs at most 2 a ds^2 / v^3 of extra time (ds = the sample spacing)
  const double ds = limits.ds_m;
  EXPECT_GE(ref->EndTime(), closed_form - 1e-12);
  EXPECT_LE(ref->EndTime(), closed_form + 4.0 * a * ds * ds / (v * v * v));

  // straight, along the heading, reaching v_max; w is exactly 0 on a line
  double v_peak = 0.0;
  for (double t = 0.0; t <= ref->EndTime(); t += 0.01) {
    const ReferenceSample s = ref->Sample(t);
    v_peak = std::max(v_peak, s.v_mps);
    EXPECT_NEAR(s.pose.theta_rad, heading, 1e-12);
    EXPECT_EQ(s.w_radps, 0.0);
    const Eigen::Vector2d p(s.pose.x_m, s.pose.y_m);
    const Eigen::Vector2d along = p - start;
    EXPECT_NEAR(along.x() * std::sin(heading) - along.y() * std::cos(heading), 0.0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(v_peak, v);

  // the profile is symmetric: half-way in time is half-way in distance (within rounding)
  const ReferenceSample mid = ref->Sample(0.5 * ref->EndTime());
  EXPECT_NEAR((Eigen::Vector2d(mid.pose.x_m, mid.pose.y_m) - start).norm(), 0.5 * distance, 1e-9);
}

TEST(WaypointPlannerTest, StartsAndEndsAtRestAtFirstAndLastWaypoint) {
  const std::vector<Eigen::Vector2d> points = {{0.0, 0.0}, {4.0, 0.0}, {4.0, 3.0}};
  const auto ref = PlanWaypoints(points, Limits());
  const ReferenceSample first = ref->Sample(0.0);
  EXPECT_EQ(first.v_mps, 0.0);
  EXPECT_EQ(first.w_radps, 0.0);
  EXPECT_NEAR(first.pose.x_m, 0.0, 1e-12);
  EXPECT_NEAR(first.pose.y_m, 0.0, 1e-12);
  for (double t : {ref->EndTime(), ref->EndTime() + 10.0}) {
    const ReferenceSample s = ref->Sample(t);
    EXPECT_EQ(s.v_mps, 0.0);
    EXPECT_EQ(s.w_radps, 0.0);
    EXPECT_NEAR(s.pose.x_m, 4.0, 1e-12);
    EXPECT_NEAR(s.pose.y_m, 3.0, 1e-12);
  }
  // the end heading is the tangent with which the path arrives (1 ms before the end, the
  // heading changes by at most w_max * 1e-3)
  EXPECT_NEAR(ref->Sample(ref->EndTime()).pose.theta_rad,
              ref->Sample(ref->EndTime() - 1e-3).pose.theta_rad, 1e-3);
}

TEST(WaypointPlannerTest, PathPassesThroughEveryWaypoint) {
  const std::vector<Eigen::Vector2d> points = {{0.0, 0.0},  {2.0, 1.0},   {3.0, -1.0},
                                               {1.0, -2.0}, {-1.0, -1.5}, {-0.5, 0.5}};
  const PlannerLimits limits = Limits();
  const auto ref = PlanWaypoints(points, limits);
  // sampled every 1 ms, the closest sample is at most half a step of arc, v_max * 0.5 ms, away
  const double dt = 1e-3;
  const double tol = 0.5 * limits.v_max_mps * dt + 1e-12;
  for (const Eigen::Vector2d& w : points) {
    double closest = std::numeric_limits<double>::infinity();
    for (double t = 0.0; t <= ref->EndTime() + dt; t += dt) {
      const ReferenceSample s = ref->Sample(t);
      closest = std::min(closest, (Eigen::Vector2d(s.pose.x_m, s.pose.y_m) - w).norm());
    }
    EXPECT_LE(closest, tol) << w.transpose();
  }

  // the plan puts each waypoint at an arc length where its path position is the waypoint
  // (within the sample spacing: the nearest sample is at most ds / 2 of arc away)
  const WaypointPlan plan = ComputeWaypointPlan(points, limits);
  ASSERT_EQ(plan.waypoint_s_m.size(), points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto j = static_cast<std::size_t>(std::lround(plan.waypoint_s_m[k] / plan.ds_m));
    EXPECT_LE((plan.p_m[j] - points[k]).norm(), 0.5 * plan.ds_m + 1e-12) << k;
  }
  EXPECT_NEAR(plan.waypoint_s_m.back(), plan.s_m.back(), 1e-9);
}

// v(t) is affine between samples with slope (v1^2 - v0^2) / (2 ds), which the forward/backward
// pass keeps within a_max, and the interval speed limits use the curvature maximum over the
// interval: all bounds hold to rounding, so the relative tolerance is 1e-9
TEST(WaypointPlannerTest, NeverExceedsSpeedYawRateLateralOrTangentialLimits) {
  std::vector<Eigen::Vector2d> points = DenseCorner();
  points.emplace_back(0.0, 4.0);  // and a wide curve onwards
  PlannerLimits limits = Limits();
  limits.a_lat_max_mps2 = 0.1;
  const auto ref = PlanWaypoints(points, limits);

  const double rel = 1e-9;
  const double dt = 1e-3;
  double w_peak = 0.0;
  double lat_peak = 0.0;
  double accel_peak = 0.0;
  ReferenceSample previous = ref->Sample(0.0);
  for (double t = dt; t <= ref->EndTime() + dt; t += dt) {
    const ReferenceSample s = ref->Sample(t);
    EXPECT_GE(s.v_mps, 0.0);
    EXPECT_LE(s.v_mps, limits.v_max_mps * (1.0 + rel)) << t;
    EXPECT_LE(std::abs(s.w_radps), limits.w_max_radps * (1.0 + rel)) << t;
    EXPECT_LE(std::abs(s.w_radps) * s.v_mps, limits.a_lat_max_mps2 * (1.0 + rel)) << t;
    // a difference quotient over dt averages the affine pieces' slopes; rounding of v is 1e-16
    const double accel = (s.v_mps - previous.v_mps) / dt;
    EXPECT_LE(std::abs(accel), limits.a_max_mps2 * (1.0 + rel) + 1e-12) << t;
    w_peak = std::max(w_peak, std::abs(s.w_radps));
    lat_peak = std::max(lat_peak, std::abs(s.w_radps) * s.v_mps);
    accel_peak = std::max(accel_peak, std::abs(accel));
    previous = s;
  }
  // every limit is active somewhere, so the checks above are not vacuous
  EXPECT_GT(w_peak, 0.9 * limits.w_max_radps);
  EXPECT_GT(lat_peak, 0.9 * limits.a_lat_max_mps2);
  EXPECT_GT(accel_peak, 0.9 * limits.a_max_mps2);
}

// the angular acceleration of the reference, d(kappa v)/dt, bounded on the paper's path: at the
// plan's samples exactly (the passes enforce it on every interval), and in the sampled
// reference at 1 ms, where the spline's curvature between the 5 mm samples adds to it; the
// other limits still hold
TEST(WaypointPlannerTest, AngularAccelerationLimitHoldsOnThePapersPath) {
  const std::vector<Eigen::Vector2d> points = {{0, 0},  {3, 0}, {4, 2.5}, {7, 2.5}, {10, 0.5},
                                               {10, 5}, {6, 6}, {2, 5.5}, {0, 3}};
  PlannerLimits limits = Limits();
  const double unlimited_end = PlanWaypoints(points, limits)->EndTime();
  limits.alpha_max_radps2 = 0.5;
  const WaypointPlan plan = ComputeWaypointPlan(points, limits);
  double chord_peak = 0.0;
  for (std::size_t j = 0; j + 1 < plan.t_s.size(); ++j) {
    const double dw =
        plan.kappa_radpm[j + 1] * plan.v_mps[j + 1] - plan.kappa_radpm[j] * plan.v_mps[j];
    chord_peak = std::max(chord_peak, std::abs(dw) / (plan.t_s[j + 1] - plan.t_s[j]));
    EXPECT_LE(plan.v_mps[j], plan.v_limit_mps[j] * (1.0 + 1e-12));
  }
  std::printf("[ measured ] peak |dw/dt| between plan samples = %.6g rad/s^2\n", chord_peak);
  EXPECT_LE(chord_peak, 0.5 * (1.0 + 1e-6));
  EXPECT_GT(chord_peak, 0.45);  // the limit is active

  const auto ref = PlanWaypoints(points, limits);
  const double dt = 1e-3;
  double peak = 0.0, peak_ts = 0.0;
  std::vector<double> w;
  for (double t = 0.0; t <= ref->EndTime() + dt; t += dt) {
    const ReferenceSample s = ref->Sample(t);
    EXPECT_LE(std::abs(s.w_radps), limits.w_max_radps * (1.0 + 1e-9)) << t;
    if (!w.empty()) peak = std::max(peak, std::abs(s.w_radps - w.back()) / dt);
    // over a control period (0.1 s), what the firmware is asked to follow
    if (w.size() >= 100) peak_ts = std::max(peak_ts, std::abs(s.w_radps - w[w.size() - 100]) / 0.1);
    w.push_back(s.w_radps);
  }
  std::printf(
      "[ measured ] peak |dw/dt| of the reference at 1 ms = %.6g, over 0.1 s = %.6g "
      "rad/s^2\n",
      peak, peak_ts);
  // within 1.25 mm the spline's curvature can bend more than between the points checked
  // (observed 1.41 times at 1 ms); over a period that averages out to within 1 % (observed 0.5 %)
  EXPECT_LE(peak_ts, 0.5 * 1.01);
  EXPECT_LE(peak, 0.5 * 1.6);
  // without the limit the corners ask for 1.7 rad/s^2; with it the path takes longer
  EXPECT_GT(ref->EndTime(), unlimited_end + 5.0);
}

TEST(WaypointPlannerTest, SharpCornerSlowsTheTurn) {
  const PlannerLimits limits = Limits();
  const WaypointPlan plan = ComputeWaypointPlan(DenseCorner(), limits);
  const auto corner = static_cast<std::size_t>(std::lround(plan.waypoint_s_m[4] / plan.ds_m));
  // cruising on the legs, below a quarter of v_max in the corner, where w_max binds; the
  // corner is the slowest place away from the start and the end (1 m each)
  const auto leg = static_cast<std::size_t>(std::lround(1.0 / plan.ds_m));
  const auto middle = plan.v_mps.begin() + static_cast<std::ptrdiff_t>(leg);
  const double v_min =
      *std::min_element(middle, plan.v_mps.end() - static_cast<std::ptrdiff_t>(leg));
  EXPECT_LT(plan.v_mps[corner], 0.25 * limits.v_max_mps);
  // the curvature peak lies within a sample or two of the waypoint
  EXPECT_NEAR(v_min, plan.v_mps[corner], 0.01);
  EXPECT_NEAR(plan.v_mps[corner] * std::abs(plan.kappa_radpm[corner]), limits.w_max_radps, 0.05);
  EXPECT_DOUBLE_EQ(plan.v_mps[leg], limits.v_max_mps);
}

// corner points alone: the legs are filled in at leg_spacing_m (0.5 m), which gives exactly the
// dense corner's knots (binary fractions), so the same slow turn; without filling in, the
// natural spline rounds the corner into a wide arc passed at nearly full speed
TEST(WaypointPlannerTest, SparseCornerIsFilledInIntoASlowTurn) {
  const std::vector<Eigen::Vector2d> sparse = {{0.0, 0.0}, {2.0, 0.0}, {2.0, 2.0}};
  PlannerLimits dense_limits = Limits();
  dense_limits.leg_spacing_m = std::numeric_limits<double>::infinity();
  const WaypointPlan filled = ComputeWaypointPlan(sparse, Limits());
  const WaypointPlan dense = ComputeWaypointPlan(DenseCorner(), dense_limits);
  ASSERT_EQ(filled.v_mps.size(), dense.v_mps.size());
  for (std::size_t i = 0; i < filled.v_mps.size(); ++i) {
    ASSERT_EQ(filled.v_mps[i], dense.v_mps[i]) << i;
  }
  ASSERT_EQ(filled.waypoint_s_m.size(), 3u);
  EXPECT_DOUBLE_EQ(filled.waypoint_s_m[1], dense.waypoint_s_m[4]);
  const auto corner = static_cast<std::size_t>(std::lround(filled.waypoint_s_m[1] / filled.ds_m));
  EXPECT_LT(filled.v_mps[corner], 0.25 * Limits().v_max_mps);

  const WaypointPlan arc = ComputeWaypointPlan(sparse, dense_limits);
  const auto arc_corner = static_cast<std::size_t>(std::lround(arc.waypoint_s_m[1] / arc.ds_m));
  EXPECT_GT(arc.v_mps[arc_corner], 0.6 * Limits().v_max_mps);
}

// a path no longer than one sample spacing still plans (two intervals at least), at rest at
// both ends
TEST(WaypointPlannerTest, PathShorterThanTheSpacingStillPlans) {
  const auto ref = PlanWaypoints({{0.0, 0.0}, {0.004, 0.0}}, Limits());
  EXPECT_GT(ref->EndTime(), 0.0);
  EXPECT_NEAR(ref->Sample(ref->EndTime()).pose.x_m, 0.004, 1e-12);
  EXPECT_EQ(ref->Sample(ref->EndTime()).v_mps, 0.0);
}

// x' = v cos(theta), y' = v sin(theta), theta' = w by central differences with h = 1e-6 s:
// where the acceleration jumps (at the samples) the truncation is up to h |jump of x''| / 2 <=
// 1e-6 * 2 a_max * (1 + kappa_max v) ~ 1e-6; round-off 1e-16 * 5 m / h ~ 1e-9; so 1e-5
TEST(WaypointPlannerTest, SamplesSatisfyUnicycleKinematics) {
  // heading near pi: the samples cross the cut
  const std::vector<Eigen::Vector2d> points = {{0.0, 0.0}, {-4.0, 0.0}, {-4.0, -3.0}};
  const auto ref = PlanWaypoints(points, Limits());
  const double h = 1e-6;
  bool crossed = false;
  for (double t = 0.01; t < ref->EndTime(); t += 0.0173) {
    const ReferenceSample s = ref->Sample(t);
    const ReferenceSample a = ref->Sample(t - h);
    const ReferenceSample b = ref->Sample(t + h);
    EXPECT_NEAR((b.pose.x_m - a.pose.x_m) / (2.0 * h), s.v_mps * std::cos(s.pose.theta_rad), 1e-5);
    EXPECT_NEAR((b.pose.y_m - a.pose.y_m) / (2.0 * h), s.v_mps * std::sin(s.pose.theta_rad), 1e-5);
    EXPECT_NEAR(WrapAngle(b.pose.theta_rad - a.pose.theta_rad) / (2.0 * h), s.w_radps, 1e-5);
    EXPECT_GT(s.pose.theta_rad, -kPi);
    EXPECT_LE(s.pose.theta_rad, kPi);
    crossed = crossed || (s.pose.theta_rad < -3.0);
  }
  EXPECT_TRUE(crossed);
}

}  // namespace
}  // namespace twistbench
