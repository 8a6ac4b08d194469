#pragma once
/// Reference trajectories for the virtual robot (q_d, v_d, w_d of eq. 2).

#include <memory>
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

/// Velocity profile integrated as a unicycle from `initial`.
/// Preconditions: knots non-empty, knots[0].t_s == 0, times non-decreasing, at most two knots
/// share a time (a repeated time is a step). After the last knot v and w hold their last value.
std::unique_ptr<Reference> MakeVelocityProfile(const Pose2& initial,
                                               std::vector<VelocityKnot> knots);

/// Limits of the waypoint planner's velocity profile.
struct PlannerLimits {
  double v_max_mps = 0.5;            ///< speed limit along the path (> 0)
  double a_max_mps2 = 0.3;           ///< tangential acceleration and deceleration limit (> 0)
  double w_max_radps = 1.0;          ///< yaw-rate limit, |kappa| v <= w_max (> 0, inf: none)
  double a_lat_max_mps2 = INFINITY;  ///< lateral acceleration limit, kappa v^2 <= a_lat (> 0)
  double ds_m = 0.005;               ///< arc-length resolution of the planned path (> 0)
};

/// Smooth (C2) path through 2-D waypoints with a time-optimal velocity profile under
/// `limits`, found by a forward/backward pass; starts and ends at rest. Past the end the virtual
/// robot stands still at the last waypoint. Preconditions: at least two waypoints, consecutive
/// waypoints distinct.
std::unique_ptr<Reference> PlanWaypoints(const std::vector<Eigen::Vector2d>& waypoints_m,
                                         const PlannerLimits& limits);

/// A time-stamped table (e.g. read from CSV), linearly interpolated (heading along the shorter
/// arc). Before the first row and after the last one the nearest row holds.
/// Preconditions: non-empty, times strictly increasing.
std::unique_ptr<Reference> MakeTableReference(std::vector<ReferenceSample> rows);

}  // namespace twistbench
