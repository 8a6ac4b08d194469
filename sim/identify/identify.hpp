#pragma once
/// Identification of a robot's velocity response from a run's log: De La Cruz and Carelli's
/// model
///
///   dv/dt = (th3/th1) w^2 - (th4/th1) v + v_ref/th1
///   dw/dt = -(th5/th2) v w - (th6/th2) w + w_ref/th2
///
/// fitted by linear least squares without differentiating the measurements. Over a control
/// period the command (v_ref, w_ref) is held, so the exact discrete-time form of each equation,
/// with the coupling term held at its mean over the period, is linear in three numbers:
///
///   v_{k+1} = a v_k + b v_ref,k + c (w^2)_k,   a = exp(-p T), b = q (1 - a)/p, c = r (1 - a)/p
///
/// for dv/dt = -p v + q v_ref + r w^2 (p = th4/th1, q = 1/th1, r = th3/th1), and the same for w.
/// Least squares gives a, b, c and their covariance; th follows in closed form, its standard
/// errors by the delta method (the Jacobian of th in a, b, c). A coupling term that the log does
/// not excite (w = 0 throughout, say) is left out: its th is reported as not identified.
/// `IdentifyLog` reads a log.csv; `FitJson` is what `twistbench identify` writes and Python
/// returns.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace twistbench::identify {

/// One row per control period: the command sent at t_k (held to t_{k+1}) and the robot's
/// velocity at t_k, before that command (log.csv's t_s, v_cmd_mps, w_cmd_radps, v_robot_mps,
/// w_robot_radps).
struct Samples {
  std::vector<double> t_s, v_cmd_mps, w_cmd_radps, v_mps, w_radps;
};

struct Options {
  /// The last share of the rows, held out of the fit and predicted from the fitted model.
  double holdout = 0.3;
};

struct Fit {
  std::array<double, 6> theta{};      ///< th1..th6 (0 where not identified)
  std::array<double, 6> std_error{};  ///< their standard errors (NaN where not identified)
  std::array<bool, 6> identified{};   ///< false: its regressor was not excited
  double period_s = 0.0;              ///< the log's period T
  std::size_t fit_rows = 0, holdout_rows = 0;
  double tau_v_s = 0.0, tau_w_s = 0.0;  ///< th1/th4, th2/th6
  double gain_v = 0.0, gain_w = 0.0;    ///< 1/th4, 1/th6: steady state at w = 0 (v = 0)
  /// RMS of (measured - simulated) over the RMS of (measured - its mean), on the fitted part
  /// and on the held-out part: 0 is a perfect prediction, 1 no better than the mean
  double nrmse_v_fit = 0.0, nrmse_w_fit = 0.0, nrmse_v_holdout = 0.0, nrmse_w_holdout = 0.0;
  /// The model simulated from the commands, each part from its own first measured velocity:
  /// one per row
  std::vector<double> v_pred_mps, w_pred_radps;
};

/// The fit, or nullopt with `why` (too few rows, a period that is not uniform, a response that
/// is not a stable first-order lag).
std::optional<Fit> Identify(const Samples& samples, const Options& options, std::string& why);

/// (v, w) at each t_k from (v0, w0) at t_0 under the held commands, by classical Runge-Kutta
/// with 10 steps per period: the model's prediction.
void Simulate(const std::array<double, 6>& theta, const Samples& samples, std::size_t begin,
              std::size_t end, std::vector<double>& v_out, std::vector<double>& w_out);

/// A log.csv's samples (its t_s, v_cmd_mps, w_cmd_radps, v_robot_mps, w_robot_radps), or
/// nullopt with `why` ("FILE:LINE:COL: ...").
std::optional<Samples> ReadSamples(const std::filesystem::path& log_csv, std::string& why);

/// The fit as JSON text: the parameters with their standard errors, the time constants and
/// gains, the NRMSEs, the rows, and `robot_dynamic`, the scenario lines that use it.
std::string FitJson(const Fit& fit, const std::string& log_name);

/// identify.csv: t_s and, for v and w, the command, the measurement and the prediction.
std::string PredictionCsv(const Samples& samples, const Fit& fit);

}  // namespace twistbench::identify
