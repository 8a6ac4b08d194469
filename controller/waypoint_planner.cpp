#include "controller/waypoint_planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "controller/check.hpp"
#include "controller/quadrature.hpp"
#include "controller/reference.hpp"

namespace twistbench {
namespace {

// longest piece of parameter one Gauss-Legendre rule integrates the arc length over; the speed
// |dp/du| of a chord-length spline varies on the scale of its spans (metres), so the rule is
// exact to round-off on pieces this short
constexpr double kMaxQuadraturePiece = 0.05;

// natural cubic spline p(u) through the waypoints, u the cumulative chord length
class PathSpline {
 public:
  struct Point {
    Eigen::Vector2d p;   // position
    Eigen::Vector2d d1;  // dp/du
    Eigen::Vector2d d2;  // d2p/du2
  };

  explicit PathSpline(const std::vector<Eigen::Vector2d>& points)
      : u_(points.size(), 0.0), p_(points), m_(points.size(), Eigen::Vector2d::Zero()) {
    const std::size_t n = points.size();
    for (std::size_t k = 1; k < n; ++k) u_[k] = u_[k - 1] + (p_[k] - p_[k - 1]).norm();

    // second derivatives m_ at the interior knots (zero at both ends), Thomas algorithm on the
    // diagonally dominant tridiagonal system of C2 continuity
    if (n < 3) return;
    std::vector<double> c(n, 0.0);
    std::vector<Eigen::Vector2d> d(n, Eigen::Vector2d::Zero());
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double h0 = u_[k] - u_[k - 1];
      const double h1 = u_[k + 1] - u_[k];
      const double sub = h0 / 6.0;
      const double diag = (h0 + h1) / 3.0;
      const Eigen::Vector2d rhs = (p_[k + 1] - p_[k]) / h1 - (p_[k] - p_[k - 1]) / h0;
      const double denom = diag - sub * c[k - 1];
      c[k] = (h1 / 6.0) / denom;
      d[k] = (rhs - sub * d[k - 1]) / denom;
    }
    for (std::size_t k = n - 2; k >= 1; --k) m_[k] = d[k] - c[k] * m_[k + 1];
  }

  double end() const { return u_.back(); }
  const std::vector<double>& knots() const { return u_; }

  Point Evaluate(double u) const { return EvaluateInSpan(Span(u), u); }

  // signed curvature at u
  double Curvature(double u) const {
    const Point q = Evaluate(u);
    const double speed = q.d1.norm();
    return (q.d1.x() * q.d2.y() - q.d1.y() * q.d2.x()) / (speed * speed * speed);
  }

  // arc length from u_a to u_b >= u_a, piecewise over the spans (the third derivative jumps at
  // the knots)
  double ArcLength(double u_a, double u_b) const {
    double length = 0.0;
    for (std::size_t k = Span(u_a); k + 1 < u_.size() && u_[k] < u_b; ++k) {
      const double lo = std::max(u_a, u_[k]);
      const double hi = std::min(u_b, u_[k + 1]);
      if (hi <= lo) continue;
      const auto pieces =
          static_cast<std::size_t>(std::max(1.0, std::ceil((hi - lo) / kMaxQuadraturePiece)));
      const double h = (hi - lo) / static_cast<double>(pieces);
      for (std::size_t j = 0; j < pieces; ++j) {
        for (std::size_t g = 0; g < kGaussNodes.size(); ++g) {
          const double u = lo + (static_cast<double>(j) + kGaussNodes[g]) * h;
          length += kGaussWeights[g] * h * EvaluateInSpan(k, u).d1.norm();
        }
      }
    }
    return length;
  }

 private:
  std::size_t Span(double u) const {
    const auto it = std::upper_bound(u_.begin(), u_.end(), u);
    const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - u_.begin() - 1));
    return std::min(k, u_.size() - 2);
  }

  Point EvaluateInSpan(std::size_t k, double u) const {
    const double h = u_[k + 1] - u_[k];
    const double a = (u_[k + 1] - u) / h;
    const double b = (u - u_[k]) / h;
    Point q;
    q.p = a * p_[k] + b * p_[k + 1] +
          ((a * a * a - a) * m_[k] + (b * b * b - b) * m_[k + 1]) * (h * h / 6.0);
    q.d1 = (p_[k + 1] - p_[k]) / h +
           ((1.0 - 3.0 * a * a) * m_[k] + (3.0 * b * b - 1.0) * m_[k + 1]) * (h / 6.0);
    q.d2 = a * m_[k] + b * m_[k + 1];
    return q;
  }

  std::vector<double> u_;           // knot parameters, cumulative chord length, m
  std::vector<Eigen::Vector2d> p_;  // waypoints
  std::vector<Eigen::Vector2d> m_;  // second derivatives at the knots
};

// parameter at which the arc length from u_lo reaches `length`: Newton on the arc length,
// safeguarded by bisection
double ParameterAtLength(const PathSpline& spline, double u_lo, double length) {
  double lo = u_lo;
  double hi = spline.end();
  const double speed0 = spline.Evaluate(u_lo).d1.norm();
  double u = (speed0 > 0.0) ? std::min(hi, u_lo + length / speed0) : 0.5 * (lo + hi);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double f = spline.ArcLength(u_lo, u) - length;
    if (std::abs(f) <= 1e-13 || hi - lo <= 1e-15) break;
    (f > 0.0 ? hi : lo) = u;
    double next = u - f / spline.Evaluate(u).d1.norm();
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    u = next;
  }
  return u;
}

// the plan at its samples, in the form Sample() needs
struct Plan {
  double ds_m = 0.0;
  std::vector<double> u;      // spline parameter
  std::vector<double> du_ds;  // d u / d s
  std::vector<double> t_s;
  std::vector<double> v_mps;
  std::vector<double> kappa_radpm;
  std::vector<double> v_limit_mps;
};

Plan BuildPlan(const PathSpline& spline, const PlannerLimits& limits) {
  Plan plan;

  // uniform arc-length samples
  const double length = spline.ArcLength(0.0, spline.end());
  const auto intervals = static_cast<std::size_t>(std::max(2.0, std::ceil(length / limits.ds_m)));
  const std::size_t n = intervals + 1;
  const double ds = length / static_cast<double>(intervals);
  plan.ds_m = ds;
  plan.u.assign(n, 0.0);
  for (std::size_t j = 1; j + 1 < n; ++j) plan.u[j] = ParameterAtLength(spline, plan.u[j - 1], ds);
  plan.u[n - 1] = spline.end();

  plan.du_ds.resize(n);
  plan.kappa_radpm.resize(n);
  std::vector<double> theta(n);
  for (std::size_t j = 0; j < n; ++j) {
    const PathSpline::Point q = spline.Evaluate(plan.u[j]);
    const double speed = q.d1.norm();
    plan.du_ds[j] = 1.0 / speed;
    plan.kappa_radpm[j] = (q.d1.x() * q.d2.y() - q.d1.y() * q.d2.x()) / (speed * speed * speed);
    theta[j] = std::atan2(q.d1.y(), q.d1.x());
  }

  // speed limit of each interval from its curvature maximum: sampled at five points, plus the
  // largest change between neighbouring points as a bound on what lies between them, and never
  // below the mean curvature |heading change| / ds (which also catches a cusp)
  const auto speed_limit = [&limits](double kappa_abs) {
    double v = limits.v_max_mps;
    if (kappa_abs > 0.0) {
      v = std::min(v, limits.w_max_radps / kappa_abs);
      v = std::min(v, std::sqrt(limits.a_lat_max_mps2 / kappa_abs));
    }
    return v;
  };
  std::vector<double> interval_limit(intervals);
  std::vector<std::array<double, 5>> interval_kappa(intervals);
  for (std::size_t i = 0; i < intervals; ++i) {
    std::array<double, 5>& k = interval_kappa[i];
    for (std::size_t q = 0; q < k.size(); ++q) {
      const double f = static_cast<double>(q) / static_cast<double>(k.size() - 1);
      k[q] = (q == 0)              ? plan.kappa_radpm[i]
             : (q + 1 == k.size()) ? plan.kappa_radpm[i + 1]
                                   : spline.Curvature(plan.u[i] + f * (plan.u[i + 1] - plan.u[i]));
    }
    double k_max = 0.0;
    double k_step = 0.0;
    for (std::size_t q = 0; q < k.size(); ++q) {
      k_max = std::fmax(k_max, std::abs(k[q]));
      if (q > 0) k_step = std::fmax(k_step, std::abs(k[q] - k[q - 1]));
    }
    const double k_mean = std::abs(WrapAngle(theta[i + 1] - theta[i])) / ds;
    interval_limit[i] = speed_limit(std::fmax(k_max + k_step, k_mean));
  }
  plan.v_limit_mps.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double before = (j > 0) ? interval_limit[j - 1] : interval_limit[j];
    const double after = (j < intervals) ? interval_limit[j] : interval_limit[j - 1];
    plan.v_limit_mps[j] = std::min(before, after);
  }

  // time-optimal profile under |dv/dt| <= a_max: forward pass, then backward pass. The passes
  // repeat with the angular-acceleration rounds below, which change few speeds each; every
  // bound sqrt(v_neighbour^2 + dv2) is kept with the neighbour's speed it came from and computed
  // again only when that speed changed: the same bits, without a sqrt a sample a pass (the
  // chain of sqrts was most of a plan's time)
  const double dv2 = 2.0 * limits.a_max_mps2 * ds;
  plan.v_mps = plan.v_limit_mps;
  plan.v_mps.front() = plan.v_mps.back() = 0.0;
  struct Bound {
    double from = std::numeric_limits<double>::quiet_NaN();  // NaN: not computed yet
    double value = 0.0;
  };
  std::vector<Bound> after_previous(n), before_next(n);
  const auto bound = [dv2](double v, Bound& b) {
    if (!(v == b.from)) b = {v, std::sqrt(v * v + dv2)};
    return b.value;
  };
  const auto accel_passes = [&] {
    for (std::size_t j = 1; j + 1 < n; ++j) {
      plan.v_mps[j] = std::min(plan.v_mps[j], bound(plan.v_mps[j - 1], after_previous[j]));
    }
    for (std::size_t j = n - 1; j-- > 1;) {
      plan.v_mps[j] = std::min(plan.v_mps[j], bound(plan.v_mps[j + 1], before_next[j]));
    }
  };
  accel_passes();

  // the angular acceleration, |d(kappa v)/dt| <= alpha_max, checked between the five curvature
  // points of each interval (a quarter of ds apart; constant tangential acceleration, so v^2 is
  // affine in s): an interval that exceeds it by a factor r has both its speeds divided by
  // sqrt(r), which scales every w difference times its time step by 1 / r. Speeds only fall, so
  // the passes, repeated with the acceleration passes, end with every interval holding.
  if (std::isfinite(limits.alpha_max_radps2)) {
    const double quarter = 0.25 * ds;
    const auto excess = [&](std::size_t i) {
      const std::array<double, 5>& k = interval_kappa[i];
      const double a2 = plan.v_mps[i] * plan.v_mps[i], b2 = plan.v_mps[i + 1] * plan.v_mps[i + 1];
      double worst = 0.0, v_last = plan.v_mps[i];
      for (std::size_t q = 1; q < k.size(); ++q) {
        const double v = std::sqrt(a2 + (b2 - a2) * 0.25 * static_cast<double>(q));
        // |dw| / dt with dt = 2 (ds / 4) / (v_last + v)
        const double rate = std::abs(k[q] * v - k[q - 1] * v_last) * (v_last + v) / (2.0 * quarter);
        worst = std::max(worst, rate / limits.alpha_max_radps2);
        v_last = v;
      }
      return worst;
    };
    // an interval's excess depends on its two speeds alone: kept with them, computed again
    // when either changed
    struct Excess {
      double a = std::numeric_limits<double>::quiet_NaN(), b = 0.0;  // NaN: not computed yet
      double r = 0.0;
    };
    std::vector<Excess> excesses(intervals);
    const auto excess_of = [&](std::size_t i) {
      Excess& e = excesses[i];
      if (!(plan.v_mps[i] == e.a && plan.v_mps[i + 1] == e.b)) {
        e = {plan.v_mps[i], plan.v_mps[i + 1], excess(i)};
      }
      return e.r;
    };
    std::vector<double> scale(n);
    for (int round = 0; round < 1000; ++round) {
      // every interval's factor from the same speeds, then each sample takes the smaller of
      // its two intervals' (a factor applied twice would slow it more than needed)
      std::fill(scale.begin(), scale.end(), 1.0);
      bool changed = false;
      for (std::size_t i = 0; i < intervals; ++i) {
        const double r = excess_of(i);
        if (r <= 1.0 + 1e-9) continue;
        const double f = (1.0 - 1e-12) / std::sqrt(r);
        scale[i] = std::min(scale[i], f);
        scale[i + 1] = std::min(scale[i + 1], f);
        changed = true;
      }
      if (!changed) break;
      for (std::size_t j = 0; j < n; ++j) plan.v_mps[j] *= scale[j];
      accel_passes();
    }
  }

  // times: constant acceleration over each interval
  plan.t_s.assign(n, 0.0);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double v_sum = plan.v_mps[j] + plan.v_mps[j + 1];
    TB_DEMAND(v_sum > 0.0);
    plan.t_s[j + 1] = plan.t_s[j] + 2.0 * ds / v_sum;
  }

  // secant slope where the path speed vanishes (an exact cusp)
  for (std::size_t j = 0; j < n; ++j) {
    if (!std::isfinite(plan.du_ds[j])) {
      const std::size_t a = (j > 0) ? j - 1 : j;
      const std::size_t b = (j + 1 < n) ? j + 1 : j;
      plan.du_ds[j] = (plan.u[b] - plan.u[a]) / (static_cast<double>(b - a) * ds);
    }
  }
  return plan;
}

class WaypointReference final : public Reference {
 public:
  WaypointReference(PathSpline spline, Plan plan)
      : spline_(std::move(spline)), plan_(std::move(plan)) {}

  ReferenceSample Sample(double t_s) const override {
    TB_DEMAND(!std::isnan(t_s));
    const std::size_t last = plan_.t_s.size() - 1;
    ReferenceSample sample;
    sample.t_s = t_s;

    // at rest before the start and after the end
    if (t_s <= 0.0 || t_s >= plan_.t_s[last]) {
      const PathSpline::Point q = spline_.Evaluate(t_s <= 0.0 ? plan_.u[0] : plan_.u[last]);
      sample.pose = {q.p.x(), q.p.y(), WrapAngle(std::atan2(q.d1.y(), q.d1.x()))};
      return sample;
    }

    // constant acceleration within the interval: v affine, s quadratic in time
    const auto it = std::upper_bound(plan_.t_s.begin(), plan_.t_s.end(), t_s);
    const auto i = std::min(static_cast<std::size_t>(it - plan_.t_s.begin()) - 1, last - 1);
    const double dt = plan_.t_s[i + 1] - plan_.t_s[i];
    const double v0 = plan_.v_mps[i];
    const double accel = (plan_.v_mps[i + 1] - v0) / dt;
    const double tau = t_s - plan_.t_s[i];
    const double v = v0 + accel * tau;
    const double s = std::clamp(v0 * tau + 0.5 * accel * tau * tau, 0.0, plan_.ds_m);

    // spline parameter at arc length s: cubic Hermite in s from u and du/ds at both samples
    const double h = plan_.ds_m;
    const double x = s / h;
    const double x2 = x * x;
    const double x3 = x2 * x;
    const double u = (2.0 * x3 - 3.0 * x2 + 1.0) * plan_.u[i] +
                     (x3 - 2.0 * x2 + x) * h * plan_.du_ds[i] +
                     (3.0 * x2 - 2.0 * x3) * plan_.u[i + 1] + (x3 - x2) * h * plan_.du_ds[i + 1];

    // pose on the path, heading along its tangent, w = kappa v
    const PathSpline::Point q = spline_.Evaluate(u);
    const double speed = q.d1.norm();
    const double kappa = (q.d1.x() * q.d2.y() - q.d1.y() * q.d2.x()) / (speed * speed * speed);
    sample.pose = {q.p.x(), q.p.y(), WrapAngle(std::atan2(q.d1.y(), q.d1.x()))};
    sample.v_mps = v;
    sample.w_radps = std::isfinite(kappa) ? kappa * v : 0.0;
    return sample;
  }

  double EndTime() const override { return plan_.t_s.back(); }

 private:
  PathSpline spline_;
  Plan plan_;
};

// the spline's knots: the waypoints, with points inserted along legs longer than the spacing;
// `original` receives the knot index of each waypoint
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& waypoints_m,
                                     double spacing_m, std::vector<std::size_t>* original) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t k = 0; k < waypoints_m.size(); ++k) {
    if (k > 0) {
      const Eigen::Vector2d& a = waypoints_m[k - 1];
      const Eigen::Vector2d& b = waypoints_m[k];
      const double pieces = std::isfinite(spacing_m) ? std::ceil((b - a).norm() / spacing_m) : 1.0;
      for (int j = 1; j < static_cast<int>(pieces); ++j) out.push_back(a + (b - a) * (j / pieces));
    }
    if (original != nullptr) original->push_back(out.size());
    out.push_back(waypoints_m[k]);
  }
  return out;
}

// a number as the loader prints it (%g)
std::string Number(double x) {
  std::ostringstream out;
  out << std::setprecision(6) << x;
  return out.str();
}

}  // namespace

std::optional<PlannerInputProblem> CheckPlannerInput(
    const std::vector<Eigen::Vector2d>& waypoints_m, const PlannerLimits& limits) {
  using Problem = PlannerInputProblem;
  if (waypoints_m.size() < 2) {
    return Problem{"waypoints_m", std::nullopt,
                   "expected at least 2 points (got " + std::to_string(waypoints_m.size()) + ")"};
  }
  double length_m = 0.0;
  for (std::size_t k = 0; k < waypoints_m.size(); ++k) {
    const Eigen::Vector2d& p = waypoints_m[k];
    if (!(p.cwiseAbs().maxCoeff() <= kMaxWaypointCoordinateM)) {
      return Problem{"waypoints_m", k,
                     "each coordinate must be in [-1e+06, 1e+06] m (got [" + Number(p.x()) + ", " +
                         Number(p.y()) + "])"};
    }
    if (k == 0) continue;
    const double leg_m = std::hypot(p.x() - waypoints_m[k - 1].x(), p.y() - waypoints_m[k - 1].y());
    if (!(leg_m >= kMinWaypointSpacingM)) {
      return Problem{"waypoints_m", k,
                     "consecutive points must be at least 0.001 m apart (got [" + Number(p.x()) +
                         ", " + Number(p.y()) + "], " + Number(leg_m) + " m from the one before)"};
    }
    length_m += leg_m;
  }
  const struct {
    const char* key;
    double value;
    bool finite;
  } positive[] = {{"v_max_mps", limits.v_max_mps, true},
                  {"a_max_mps2", limits.a_max_mps2, true},
                  {"w_max_radps", limits.w_max_radps, false},
                  {"a_lat_max_mps2", limits.a_lat_max_mps2, false},
                  {"alpha_max_radps2", limits.alpha_max_radps2, false}};
  for (const auto& limit : positive) {
    if (!(limit.value > 0.0) || (limit.finite && !std::isfinite(limit.value))) {
      return Problem{limit.key, std::nullopt,
                     std::string("must be > 0") + (limit.finite ? " and finite" : "") + " (got " +
                         Number(limit.value) + ")"};
    }
    // a limit of 1e-309 (a denormal) made the planned times overflow to infinity: a speed at a
    // sample is at least about the smallest limit over the path's curvature, so above this
    // floor every time of a plan of at most kMaxPlanSamples stays finite
    if (limit.value < kMinPlannerLimit) {
      return Problem{limit.key, std::nullopt,
                     "must be at least " + Number(kMinPlannerLimit) +
                         " (a smaller limit gives a plan of infinite duration; got " +
                         Number(limit.value) + ")"};
    }
  }
  if (!(limits.ds_m >= 1e-4 && limits.ds_m <= 1.0)) {
    return Problem{"ds_m", std::nullopt,
                   "must be in [0.0001, 1] (got " + Number(limits.ds_m) + ")"};
  }
  if (!(limits.leg_spacing_m >= kMinWaypointSpacingM)) {
    return Problem{"leg_spacing_m", std::nullopt,
                   "must be >= 0.001 m, the closest waypoints may be (got " +
                       Number(limits.leg_spacing_m) + ")"};
  }
  if (const double samples = length_m / limits.ds_m; samples > kMaxPlanSamples) {
    return Problem{"ds_m", std::nullopt,
                   "the path is " + Number(length_m) + " m long: " + Number(samples) +
                       " samples of ds_m = " + Number(limits.ds_m) + " m, more than the " +
                       Number(kMaxPlanSamples) + " a plan may have (raise ds_m)"};
  }
  if (const double knots = length_m / limits.leg_spacing_m; knots > kMaxPlanSamples) {
    return Problem{"leg_spacing_m", std::nullopt,
                   "the path is " + Number(length_m) + " m long: " + Number(knots) +
                       " points every leg_spacing_m = " + Number(limits.leg_spacing_m) +
                       " m, more than the " + Number(kMaxPlanSamples) +
                       " a plan may have (raise leg_spacing_m)"};
  }
  return std::nullopt;
}

WaypointPlan ComputeWaypointPlan(const std::vector<Eigen::Vector2d>& waypoints_m,
                                 const PlannerLimits& limits) {
  TB_DEMAND(!CheckPlannerInput(waypoints_m, limits));
  std::vector<std::size_t> original;
  const PathSpline spline(Densify(waypoints_m, limits.leg_spacing_m, &original));
  Plan plan = BuildPlan(spline, limits);

  WaypointPlan out;
  out.ds_m = plan.ds_m;
  const std::size_t n = plan.u.size();
  for (std::size_t j = 0; j < n; ++j) {
    const PathSpline::Point q = spline.Evaluate(plan.u[j]);
    out.s_m.push_back(static_cast<double>(j) * plan.ds_m);
    out.p_m.push_back(q.p);
    out.theta_rad.push_back(WrapAngle(std::atan2(q.d1.y(), q.d1.x())));
  }
  out.t_s = std::move(plan.t_s);
  out.kappa_radpm = std::move(plan.kappa_radpm);
  out.v_limit_mps = std::move(plan.v_limit_mps);
  out.v_mps = std::move(plan.v_mps);

  // the waypoints lie at their spline knots
  const std::vector<double>& knots = spline.knots();
  std::vector<double> knot_s{0.0};
  for (std::size_t k = 1; k < knots.size(); ++k) {
    knot_s.push_back(knot_s.back() + spline.ArcLength(knots[k - 1], knots[k]));
  }
  for (std::size_t k : original) out.waypoint_s_m.push_back(knot_s[k]);
  return out;
}

std::unique_ptr<Reference> PlanWaypoints(const std::vector<Eigen::Vector2d>& waypoints_m,
                                         const PlannerLimits& limits) {
  TB_DEMAND(!CheckPlannerInput(waypoints_m, limits));
  PathSpline spline(Densify(waypoints_m, limits.leg_spacing_m, nullptr));
  Plan plan = BuildPlan(spline, limits);
  return std::make_unique<WaypointReference>(std::move(spline), std::move(plan));
}

}  // namespace twistbench
