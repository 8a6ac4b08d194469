#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <memory>
#include <vector>

#include "controller/check.hpp"
#include "controller/quadrature.hpp"
#include "controller/reference.hpp"

namespace twistbench {
namespace {

// longest integration step of the table; 5-point Gauss-Legendre over a step of length h has an
// error of order (|w| h)^10 relative, i.e. round-off for any realistic yaw rate
constexpr double kTableStep_s = 0.01;

// v and w affine in time on [t0, next knot): v = v0 + dv (t - t0), w = w0 + dw (t - t0)
struct Segment {
  double t0_s = 0.0;
  double v0_mps = 0.0;
  double w0_radps = 0.0;
  double dv_mps2 = 0.0;
  double dw_radps2 = 0.0;
};

// pose with an unwrapped heading, so that the integration never sees the cut at pi
struct State {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

struct Entry {
  double t_s = 0.0;
  State state;
  std::size_t segment = 0;
};

// sin(u) / u, finite at u = 0
double Sinc(double u) { return (u == 0.0) ? 1.0 : std::sin(u) / u; }

// integrates the unicycle over [t_from, t_to] inside one segment; theta is exact (quadratic in
// time), x and y are exact for constant v, w and Gauss-Legendre otherwise (t_to - t_from must
// then be at most kTableStep_s)
State Advance(const Segment& seg, const State& from, double t_from_s, double t_to_s) {
  const double h = t_to_s - t_from_s;
  const double v0 = seg.v0_mps + seg.dv_mps2 * (t_from_s - seg.t0_s);
  const double w0 = seg.w0_radps + seg.dw_radps2 * (t_from_s - seg.t0_s);
  State to = from;
  to.theta_rad = from.theta_rad + w0 * h + 0.5 * seg.dw_radps2 * h * h;

  // constant twist: arc of a circle (or a segment of a line) in closed form
  if (seg.dv_mps2 == 0.0 && seg.dw_radps2 == 0.0) {
    const double half = 0.5 * w0 * h;
    const double chord = v0 * h * Sinc(half);
    to.x_m += chord * std::cos(from.theta_rad + half);
    to.y_m += chord * std::sin(from.theta_rad + half);
    return to;
  }

  // otherwise quadrature of v cos(theta), v sin(theta)
  for (std::size_t k = 0; k < kGaussNodes.size(); ++k) {
    const double tau = kGaussNodes[k] * h;
    const double v = v0 + seg.dv_mps2 * tau;
    const double theta = from.theta_rad + w0 * tau + 0.5 * seg.dw_radps2 * tau * tau;
    to.x_m += kGaussWeights[k] * h * v * std::cos(theta);
    to.y_m += kGaussWeights[k] * h * v * std::sin(theta);
  }
  return to;
}

class VelocityProfile final : public Reference {
 public:
  VelocityProfile(const Pose2& initial, const std::vector<VelocityKnot>& knots) {
    // segments of positive length; a repeated time (a step) contributes none
    for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
      const VelocityKnot& a = knots[k];
      const VelocityKnot& b = knots[k + 1];
      const double length = b.t_s - a.t_s;
      if (length <= 0.0) continue;
      segments_.push_back({a.t_s, a.v_mps, a.w_radps, (b.v_mps - a.v_mps) / length,
                           (b.w_radps - a.w_radps) / length});
      ends_.push_back(b.t_s);
    }
    // after the last knot v and w hold
    segments_.push_back({knots.back().t_s, knots.back().v_mps, knots.back().w_radps, 0.0, 0.0});
    end_time_s_ = knots.back().t_s;

    // table of the integrated pose: an entry at every knot and uniform steps in between
    State state{initial.x_m, initial.y_m, initial.theta_rad};
    for (std::size_t i = 0; i + 1 < segments_.size(); ++i) {
      const Segment& seg = segments_[i];
      const double length = ends_[i] - seg.t0_s;
      const auto steps = static_cast<std::size_t>(std::max(1.0, std::ceil(length / kTableStep_s)));
      const double h = length / static_cast<double>(steps);
      for (std::size_t j = 0; j < steps; ++j) {
        const double t0 = seg.t0_s + static_cast<double>(j) * h;
        const double t1 = (j + 1 == steps) ? ends_[i] : t0 + h;
        table_.push_back({t0, state, i});
        state = Advance(seg, state, t0, t1);
      }
    }
    table_.push_back({end_time_s_, state, segments_.size() - 1});
  }

  ReferenceSample Sample(double t_s) const override {
    TB_DEMAND(!std::isnan(t_s));
    // before 0 the virtual robot is at its initial state
    const double t = std::max(t_s, 0.0);
    const auto it = std::upper_bound(table_.begin(), table_.end(), t,
                                     [](double value, const Entry& e) { return value < e.t_s; });
    const Entry& entry = *std::prev(it);
    const Segment& seg = segments_[entry.segment];
    const State state = Advance(seg, entry.state, entry.t_s, t);

    ReferenceSample sample;
    sample.t_s = t_s;
    sample.pose = {state.x_m, state.y_m, WrapAngle(state.theta_rad)};
    sample.v_mps = seg.v0_mps + seg.dv_mps2 * (t - seg.t0_s);
    sample.w_radps = seg.w0_radps + seg.dw_radps2 * (t - seg.t0_s);
    return sample;
  }

  double EndTime() const override { return end_time_s_; }

 private:
  std::vector<Segment> segments_;  // the last one is the hold after the last knot
  std::vector<double> ends_;       // end time of each segment but the hold, s
  std::vector<Entry> table_;       // increasing times, the first at 0, the last at end_time_s_
  double end_time_s_ = 0.0;
};

}  // namespace

std::unique_ptr<Reference> MakeVelocityProfile(const Pose2& initial,
                                               std::vector<VelocityKnot> knots) {
  TB_DEMAND(!knots.empty());
  TB_DEMAND(knots.front().t_s == 0.0);
  for (std::size_t k = 0; k < knots.size(); ++k) {
    TB_DEMAND(std::isfinite(knots[k].t_s) && std::isfinite(knots[k].v_mps) &&
              std::isfinite(knots[k].w_radps));
    if (k + 1 < knots.size()) TB_DEMAND(knots[k + 1].t_s >= knots[k].t_s);
    if (k + 2 < knots.size()) TB_DEMAND(knots[k + 2].t_s > knots[k].t_s);
  }
  TB_DEMAND(std::isfinite(initial.x_m) && std::isfinite(initial.y_m) &&
            std::isfinite(initial.theta_rad));
  return std::make_unique<VelocityProfile>(initial, knots);
}

}  // namespace twistbench
