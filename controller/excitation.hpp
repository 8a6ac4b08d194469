#pragma once
/// Excitation signals for identifying a robot's velocity response: a run with
/// `controller.feedback: none` sends the reference's own (v_d, w_d) as the command, and a
/// `multisine` reference is such a signal. Pure computation, no I/O.

#include <vector>

#include "controller/reference.hpp"

namespace twistbench {

/// A sum of sines on v and on w about their means, each within +-amplitude.
///
/// Each channel is mean + (amplitude / n) sum_k sin(2 pi f_k (t - start) + phi_k) for its n
/// frequencies f_k, so it never leaves [mean - amplitude, mean + amplitude]. The phases are
/// Schroeder's, phi_k = -pi k (k - 1) / n (a low crest factor: more power within the same
/// bound); w takes them in the reverse order, so that v and w are not the same signal. Before
/// start_s both are 0 (the robot at rest); from start_s on the signal holds, its means included.
struct MultisineSpec {
  double v_mean_mps = 0.0;
  double v_amplitude_mps = 0.0;  ///< >= 0
  double w_mean_radps = 0.0;
  double w_amplitude_radps = 0.0;      ///< >= 0
  std::vector<double> frequencies_hz;  ///< > 0, distinct, at least one
  double start_s = 0.0;                ///< >= 0
};

/// The command at t (v_mps, w_radps).
Twist2 MultisineAt(const MultisineSpec& spec, double t_s);

/// Knots of a velocity profile that follows the multisine every `step_s` from 0 to
/// `duration_s` (a step at start_s), for MakeVelocityProfile: the virtual robot that drives the
/// signal. Preconditions: step_s > 0, duration_s >= 0, the spec as documented.
std::vector<VelocityKnot> MultisineKnots(const MultisineSpec& spec, double duration_s,
                                         double step_s);

}  // namespace twistbench
