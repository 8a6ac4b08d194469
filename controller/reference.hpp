#pragma once
/// Reference trajectories for the virtual robot (q_d, v_d, w_d of eq. 2).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/types.hpp"

namespace twistbench {

/// A reference trajectory: the virtual robot's state as a function of time.
/// Implementations are immutable after construction; Sample() is const and thread-safe.
class Reference {
 public:
  virtual ~Reference() = default;
  /// State at time t_s (>= 0). Past EndTime() the virtual robot holds its final state as
  /// each implementation documents.
  virtual ReferenceSample Sample(double t_s) const = 0;
  /// Time at which the trajectory ends, s.
  virtual double EndTime() const = 0;
};

/// A knot of a velocity profile: v and w at time t, linearly interpolated between knots.
struct VelocityKnot {
  double t_s = 0.0;
  double v_mps = 0.0;
  double w_radps = 0.0;
};

/// Velocity profile integrated as a unicycle from `initial` (heading exact, x and y to
/// round-off: closed form for constant twist, Gauss-Legendre over steps <= 10 ms otherwise).
/// Preconditions: knots non-empty and finite, knots[0].t_s == 0, times non-decreasing, at most
/// two knots share a time (a repeated time is a step: the second knot's values hold from that
/// time on). After the last knot v and w hold their last value, so the pose keeps moving;
/// EndTime() is the last knot's time. Before t = 0 the initial state holds. Sample is O(log n).
std::unique_ptr<Reference> MakeVelocityProfile(const Pose2& initial,
                                               std::vector<VelocityKnot> knots);

/// Limits of the waypoint planner's velocity profile.
struct PlannerLimits {
  double v_max_mps = 0.5;            ///< speed limit along the path (> 0)
  double a_max_mps2 = 0.3;           ///< tangential acceleration and deceleration limit (> 0)
  double w_max_radps = 1.0;          ///< yaw-rate limit, |kappa| v <= w_max (> 0, inf: none)
  double a_lat_max_mps2 = INFINITY;  ///< lateral acceleration limit, kappa v^2 <= a_lat (> 0)
  /// angular-acceleration limit of the reference, |d(kappa v)/dt| <= alpha_max (> 0, inf:
  /// none): set it within the firmware's RotAccel so the virtual robot's own w is feasible
  double alpha_max_radps2 = INFINITY;
  double ds_m = 0.005;  ///< arc-length resolution of the planned path (> 0)
  /// Legs longer than this get evenly spaced points inserted before the spline is fitted, so
  /// the path follows the polyline and its corners stay sharp (> 0; inf: a spline through the
  /// given points only, which rounds sparse corners into wide arcs).
  double leg_spacing_m = 0.5;

  bool operator==(const PlannerLimits&) const = default;
};

/// The planner's bounds on its input: coordinates within 1000 km of the origin (beyond, the
/// spline's arithmetic loses its metres), consecutive waypoints and inserted leg points at least
/// 1 mm apart (closer ones give the chord-length spline spans it cannot resolve), and at most
/// kMaxPlanSamples samples of ds_m and knots of leg_spacing_m along the polyline.
inline constexpr double kMaxWaypointCoordinateM = 1e6;
inline constexpr double kMinWaypointSpacingM = 1e-3;
inline constexpr double kMaxPlanSamples = 5e5;  // 280,000 alpha-limited samples plan in 1.3 s
/// The smallest v_max, a_max, w_max, a_lat_max and alpha_max the planner takes (SI units): below
/// it, a denormal limit such as 1e-309 made a plan's times overflow to infinity.
inline constexpr double kMinPlannerLimit = 1e-9;

/// Why PlanWaypoints() cannot take its input: the key of the offending value (`waypoints_m`,
/// with the index of the point, or a PlannerLimits key) and what is wrong with it.
struct PlannerInputProblem {
  std::string key;
  std::optional<std::size_t> index;
  std::string message;
};

/// The preconditions of PlanWaypoints() and ComputeWaypointPlan(), checked: nothing when the
/// planner takes the input, else the first problem. The loader refuses what this refuses, so no
/// scenario reaches the planner's assertions.
std::optional<PlannerInputProblem> CheckPlannerInput(
    const std::vector<Eigen::Vector2d>& waypoints_m, const PlannerLimits& limits);

/// Smooth (C2) path through 2-D waypoints with a time-optimal velocity profile under
/// `limits`, found by a forward/backward pass; starts and ends at rest. The path is a natural
/// cubic spline in x and y over cumulative chord length (straight for two waypoints; with few,
/// far-apart waypoints it turns in wide arcs that overshoot corners, with dense ones it hugs the
/// polyline and corners become slow, tight turns). Samples satisfy eq. (2): heading along the
/// tangent, w = kappa v, |dv/dt| <= a_max. Before t = 0 and past the end the virtual robot stands
/// still (v = w = 0) at the first or last waypoint. Precondition: CheckPlannerInput() finds
/// nothing. A path
/// that doubles back on itself exactly (a cusp) is crawled through with a jump in heading.
/// waypoint_planner.hpp exposes the plan (curvature, speed limit, profile) for plots.
std::unique_ptr<Reference> PlanWaypoints(const std::vector<Eigen::Vector2d>& waypoints_m,
                                         const PlannerLimits& limits);

/// A time-stamped table (e.g. read from CSV), linearly interpolated (heading along the shorter
/// arc, wrapped to (-pi, pi]). Before the first row and after the last one the virtual robot
/// stands still at the nearest row's pose (v = w = 0); at a row's time exactly, that row.
/// EndTime() is the last row's time. Preconditions: non-empty, finite, times strictly
/// increasing.
std::unique_ptr<Reference> MakeTableReference(std::vector<ReferenceSample> rows);

}  // namespace twistbench
