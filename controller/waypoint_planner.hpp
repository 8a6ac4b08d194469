#pragma once
/// Internals of PlanWaypoints() (controller/reference.hpp), exposed for plots and tests.

#include <vector>

#include <Eigen/Core>

#include "controller/reference.hpp"

namespace twistbench {

/// The path and velocity profile PlanWaypoints() follows, at its arc-length samples.
/// The path is a natural cubic spline in x and y, parameterised by cumulative chord length,
/// resampled at a uniform arc-length spacing ds <= limits.ds_m. Between samples i and i+1 the
/// speed is affine in time (constant tangential acceleration (v[i+1]^2 - v[i]^2) / (2 ds)), so
/// |dv/dt| <= a_max everywhere, and the yaw-rate and lateral limits hold between samples too
/// (v_limit uses the curvature maximum over both adjacent intervals).
struct WaypointPlan {
  double ds_m = 0.0;                 ///< arc-length spacing of the samples
  std::vector<double> s_m;           ///< arc length of each sample, from 0 to the length
  std::vector<double> t_s;           ///< time at which the virtual robot passes it
  std::vector<Eigen::Vector2d> p_m;  ///< position in W
  std::vector<double> theta_rad;     ///< tangent direction, wrapped to (-pi, pi]
  std::vector<double> kappa_radpm;   ///< signed curvature, 1/m (left turn > 0)
  std::vector<double> v_limit_mps;   ///< min(v_max, w_max/|kappa|, sqrt(a_lat/|kappa|))
  std::vector<double> v_mps;         ///< planned speed, <= v_limit, 0 at both ends
  std::vector<double> waypoint_s_m;  ///< arc length at which each waypoint lies
};

/// Computes the plan of PlanWaypoints(waypoints_m, limits); same preconditions.
WaypointPlan ComputeWaypointPlan(const std::vector<Eigen::Vector2d>& waypoints_m,
                                 const PlannerLimits& limits);

}  // namespace twistbench
