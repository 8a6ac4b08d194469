#include "controller/excitation.hpp"

#include <cmath>
#include <numbers>

#include "controller/check.hpp"

namespace twistbench {

namespace {

double Sum(const std::vector<double>& f, double t, bool reversed) {
  const auto n = static_cast<double>(f.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto k = static_cast<double>(reversed ? f.size() - i : i + 1);
    const double phase = -std::numbers::pi * k * (k - 1.0) / n;
    sum += std::sin(2.0 * std::numbers::pi * f[i] * t + phase);
  }
  return sum / n;
}

}  // namespace

Twist2 MultisineAt(const MultisineSpec& spec, double t_s) {
  if (t_s < spec.start_s || spec.frequencies_hz.empty()) return {};
  const double t = t_s - spec.start_s;
  return {spec.v_mean_mps + spec.v_amplitude_mps * Sum(spec.frequencies_hz, t, false),
          spec.w_mean_radps + spec.w_amplitude_radps * Sum(spec.frequencies_hz, t, true)};
}

std::vector<VelocityKnot> MultisineKnots(const MultisineSpec& spec, double duration_s,
                                         double step_s) {
  TB_DEMAND(step_s > 0.0 && duration_s >= 0.0);
  std::vector<VelocityKnot> knots;
  const auto steps = static_cast<long>(std::ceil(duration_s / step_s - 1e-9));
  knots.reserve(static_cast<std::size_t>(steps) + 3);
  bool started = spec.start_s <= 0.0;
  for (long i = 0; i <= steps; ++i) {
    const double t = std::min(duration_s, static_cast<double>(i) * step_s);
    if (!started && t >= spec.start_s) {
      // the step onto the signal: at rest until start_s, then the signal
      knots.push_back({spec.start_s, 0.0, 0.0});
      const Twist2 at = MultisineAt(spec, spec.start_s);
      knots.push_back({spec.start_s, at.v_mps, at.w_radps});
      started = true;
      if (t == spec.start_s) continue;
    }
    const Twist2 at = MultisineAt(spec, t);
    knots.push_back({t, at.v_mps, at.w_radps});
  }
  return knots;
}

}  // namespace twistbench
