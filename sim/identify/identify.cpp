#include "sim/identify/identify.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sim/io/csv.hpp"

namespace twistbench::identify {

namespace {

struct Channel {
  double a = 0.0, b = 0.0, c = 0.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  bool coupled = false;  ///< c fitted (its regressor excited)
};

// y = a x + b u + c q by least squares, q dropped when it carries nothing
std::optional<Channel> FitChannel(const Eigen::VectorXd& y, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& u, const Eigen::VectorXd& q,
                                  std::string& why, const char* name) {
  const Eigen::Index n = y.size();
  const bool coupled = q.cwiseAbs().maxCoeff() > 1e-9;
  const Eigen::Index p = coupled ? 3 : 2;
  Eigen::MatrixXd X(n, p);
  X.col(0) = x;
  X.col(1) = u;
  if (coupled) X.col(2) = q;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(X);
  if (qr.rank() < p || n <= p) {
    why = fmt::format(
        "the {} channel is not excited: its command and response carry too little "
        "to fit (rank {} of {})",
        name, qr.rank(), p);
    return std::nullopt;
  }
  const Eigen::VectorXd beta = qr.solve(y);
  const Eigen::VectorXd r = y - X * beta;
  const double s2 = r.squaredNorm() / static_cast<double>(n - p);
  const Eigen::MatrixXd xtx_inv = (X.transpose() * X).inverse();
  Channel ch;
  ch.a = beta(0);
  ch.b = beta(1);
  ch.c = coupled ? beta(2) : 0.0;
  ch.coupled = coupled;
  ch.cov.topLeftCorner(p, p) = s2 * xtx_inv;
  if (std::abs(ch.a) < 1e-6 && ch.b > 0.0) {
    why = fmt::format(
        "the {} channel follows its command within one period (v_(k+1) = {:.6g} "
        "u_k): no lag to fit at this period (an ideal robot)",
        name, ch.b);
    return std::nullopt;
  }
  if (!(ch.a > 0.0 && ch.a < 1.0 && ch.b > 0.0)) {
    why = fmt::format(
        "the {} channel is not a stable first-order lag: v_(k+1) = {:.6g} v_k + "
        "{:.6g} u_k (a must be in (0, 1), b > 0)",
        name, ch.a, ch.b);
    return std::nullopt;
  }
  return ch;
}

// (a, b, c) of a period T -> (th_mass, th_damping, th_coupling) of
// dx/dt = -(th_d/th_m) x + u/th_m + (th_c/th_m) q
Eigen::Vector3d Theta(const Eigen::Vector3d& abc, double period_s) {
  const double a = abc(0), b = abc(1), c = abc(2);
  const double p = -std::log(a) / period_s;
  const double g = (1.0 - a) / p;
  const double th_m = g / b;  // 1/q
  return {th_m, p * th_m, c / g * th_m};
}

// th and its covariance by the delta method (a central-difference Jacobian)
void ThetaWithCov(const Channel& ch, double period_s, Eigen::Vector3d& th, Eigen::Matrix3d& cov) {
  const Eigen::Vector3d abc(ch.a, ch.b, ch.c);
  th = Theta(abc, period_s);
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int j = 0; j < 3; ++j) {
    if (j == 2 && !ch.coupled) continue;
    const double h = 1e-6 * std::max(std::abs(abc(j)), 1e-6);
    Eigen::Vector3d up = abc, down = abc;
    up(j) += h;
    down(j) -= h;
    J.col(j) = (Theta(up, period_s) - Theta(down, period_s)) / (2.0 * h);
  }
  cov = J * ch.cov * J.transpose();
}

double Nrmse(const std::vector<double>& y, const std::vector<double>& pred, std::size_t begin,
             std::size_t end) {
  double mean = 0.0;
  for (std::size_t i = begin; i < end; ++i) mean += y[i];
  mean /= static_cast<double>(end - begin);
  double err = 0.0, var = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    err += (y[i] - pred[i]) * (y[i] - pred[i]);
    var += (y[i] - mean) * (y[i] - mean);
  }
  return var > 0.0 ? std::sqrt(err / var) : (err > 0.0 ? INFINITY : 0.0);
}

}  // namespace

void Simulate(const std::array<double, 6>& th, const Samples& s, std::size_t begin, std::size_t end,
              std::vector<double>& v_out, std::vector<double>& w_out) {
  v_out.resize(s.t_s.size());
  w_out.resize(s.t_s.size());
  if (begin >= end) return;
  double v = s.v_mps[begin], w = s.w_radps[begin];
  const auto f = [&](double vv, double ww, double ur, double wr, double& dv, double& dw) {
    dv = (th[2] * ww * ww - th[3] * vv + ur) / th[0];
    dw = (-th[4] * vv * ww - th[5] * ww + wr) / th[1];
  };
  for (std::size_t k = begin; k < end; ++k) {
    v_out[k] = v;
    w_out[k] = w;
    if (k + 1 == end) break;
    const double h = (s.t_s[k + 1] - s.t_s[k]) / 10.0;
    const double ur = s.v_cmd_mps[k], wr = s.w_cmd_radps[k];
    for (int i = 0; i < 10; ++i) {
      double k1v, k1w, k2v, k2w, k3v, k3w, k4v, k4w;
      f(v, w, ur, wr, k1v, k1w);
      f(v + 0.5 * h * k1v, w + 0.5 * h * k1w, ur, wr, k2v, k2w);
      f(v + 0.5 * h * k2v, w + 0.5 * h * k2w, ur, wr, k3v, k3w);
      f(v + h * k3v, w + h * k3w, ur, wr, k4v, k4w);
      v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
  }
}

std::optional<Fit> Identify(const Samples& s, const Options& options, std::string& why) {
  const std::size_t n = s.t_s.size();
  if (s.v_cmd_mps.size() != n || s.w_cmd_radps.size() != n || s.v_mps.size() != n ||
      s.w_radps.size() != n) {
    why = "the columns differ in length";
    return std::nullopt;
  }
  if (!(options.holdout >= 0.0 && options.holdout < 1.0)) {
    why = fmt::format("the held-out share must be in [0, 1) (got {})", options.holdout);
    return std::nullopt;
  }
  const auto holdout =
      static_cast<std::size_t>(std::floor(options.holdout * static_cast<double>(n)));
  const std::size_t fit_rows = n - holdout;
  constexpr std::size_t kMinRows = 10;
  if (fit_rows < kMinRows || (holdout > 0 && holdout < kMinRows)) {
    why = fmt::format("{} rows: the fit needs {} and a held-out part as many", n, kMinRows);
    return std::nullopt;
  }
  // a uniform period: the exact discretisation holds for one T
  const double period = (s.t_s[n - 1] - s.t_s[0]) / static_cast<double>(n - 1);
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = s.t_s[k] - s.t_s[k - 1];
    if (!(std::abs(dt - period) <= 1e-6 * period + 1e-9)) {
      why = fmt::format(
          "the rows are not evenly spaced: t = {} s follows t = {} s (the period "
          "is {} s)",
          s.t_s[k], s.t_s[k - 1], period);
      return std::nullopt;
    }
  }
  const auto m = static_cast<Eigen::Index>(fit_rows - 1);
  Eigen::VectorXd yv(m), xv(m), uv(m), qv(m), yw(m), xw(m), uw(m), qw(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto k = static_cast<std::size_t>(i);
    yv(i) = s.v_mps[k + 1];
    xv(i) = s.v_mps[k];
    uv(i) = s.v_cmd_mps[k];
    qv(i) = 0.5 * (s.w_radps[k] * s.w_radps[k] + s.w_radps[k + 1] * s.w_radps[k + 1]);
    yw(i) = s.w_radps[k + 1];
    xw(i) = s.w_radps[k];
    uw(i) = s.w_cmd_radps[k];
    qw(i) = 0.5 * (s.v_mps[k] * s.w_radps[k] + s.v_mps[k + 1] * s.w_radps[k + 1]);
  }
  const auto cv = FitChannel(yv, xv, uv, qv, why, "v");
  if (!cv) return std::nullopt;
  const auto cw = FitChannel(yw, xw, uw, qw, why, "w");
  if (!cw) return std::nullopt;

  Fit fit;
  fit.period_s = period;
  fit.fit_rows = fit_rows;
  fit.holdout_rows = holdout;
  Eigen::Vector3d tv, tw;
  Eigen::Matrix3d Cv, Cw;
  ThetaWithCov(*cv, period, tv, Cv);
  ThetaWithCov(*cw, period, tw, Cw);
  // v: th1 (mass), th4 (damping), th3 (coupling w^2, +); w: th2, th6, th5 (coupling v w, -)
  fit.theta = {tv(0), tw(0), tv(2), tv(1), -tw(2), tw(1)};
  fit.std_error = {std::sqrt(Cv(0, 0)), std::sqrt(Cw(0, 0)), std::sqrt(Cv(2, 2)),
                   std::sqrt(Cv(1, 1)), std::sqrt(Cw(2, 2)), std::sqrt(Cw(1, 1))};
  fit.identified = {true, true, cv->coupled, true, cw->coupled, true};
  for (std::size_t i = 0; i < 6; ++i) {
    if (!fit.identified[i]) fit.std_error[i] = NAN;
  }
  fit.tau_v_s = fit.theta[0] / fit.theta[3];
  fit.tau_w_s = fit.theta[1] / fit.theta[5];
  fit.gain_v = 1.0 / fit.theta[3];
  fit.gain_w = 1.0 / fit.theta[5];
  // the predictions: each part from its own first measurement
  std::vector<double> v_fit, w_fit, v_hold, w_hold;
  Simulate(fit.theta, s, 0, fit_rows, v_fit, w_fit);
  Simulate(fit.theta, s, fit_rows, n, v_hold, w_hold);
  fit.v_pred_mps.resize(n);
  fit.w_pred_radps.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    fit.v_pred_mps[k] = k < fit_rows ? v_fit[k] : v_hold[k];
    fit.w_pred_radps[k] = k < fit_rows ? w_fit[k] : w_hold[k];
  }
  fit.nrmse_v_fit = Nrmse(s.v_mps, fit.v_pred_mps, 0, fit_rows);
  fit.nrmse_w_fit = Nrmse(s.w_radps, fit.w_pred_radps, 0, fit_rows);
  if (holdout > 0) {
    fit.nrmse_v_holdout = Nrmse(s.v_mps, fit.v_pred_mps, fit_rows, n);
    fit.nrmse_w_holdout = Nrmse(s.w_radps, fit.w_pred_radps, fit_rows, n);
  } else {
    fit.nrmse_v_holdout = fit.nrmse_w_holdout = NAN;
  }
  return fit;
}

std::optional<Samples> ReadSamples(const std::filesystem::path& log_csv, std::string& why) {
  const csv::Columns c = csv::ReadColumns(
      log_csv.string(), {"t_s", "v_cmd_mps", "w_cmd_radps", "v_robot_mps", "w_robot_radps"});
  if (!c.ok()) {
    why = c.error;
    return std::nullopt;
  }
  return Samples{c.values[0], c.values[1], c.values[2], c.values[3], c.values[4]};
}

namespace {

nlohmann::ordered_json Number(double x) {
  return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::string FitJson(const Fit& fit, const std::string& log_name) {
  nlohmann::ordered_json j;
  j["model"] =
      "De La Cruz and Carelli: dv/dt = (th3/th1) w^2 - (th4/th1) v + v_ref/th1, "
      "dw/dt = -(th5/th2) v w - (th6/th2) w + w_ref/th2";
  j["method"] = "least squares on the exact discretisation over each period (the command held)";
  j["log"] = log_name;
  j["period_s"] = fit.period_s;
  j["rows"] = {{"fit", fit.fit_rows}, {"holdout", fit.holdout_rows}};
  j["theta"] = nlohmann::ordered_json::array();
  j["std_error"] = nlohmann::ordered_json::array();
  j["identified"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < 6; ++i) {
    j["theta"].push_back(fit.theta[i]);
    j["std_error"].push_back(Number(fit.std_error[i]));
    j["identified"].push_back(fit.identified[i]);
  }
  j["tau_v_s"] = fit.tau_v_s;
  j["tau_w_s"] = fit.tau_w_s;
  j["gain_v"] = fit.gain_v;
  j["gain_w"] = fit.gain_w;
  j["nrmse"] = {{"v_fit", Number(fit.nrmse_v_fit)},
                {"w_fit", Number(fit.nrmse_w_fit)},
                {"v_holdout", Number(fit.nrmse_v_holdout)},
                {"w_holdout", Number(fit.nrmse_w_holdout)}};
  j["robot_dynamic"] = fmt::format(
      "robot: {{backend: dynamic, dynamic: {{theta: [{:.6g}, {:.6g}, "
      "{:.6g}, {:.6g}, {:.6g}, {:.6g}]}}}}",
      fit.theta[0], fit.theta[1], fit.theta[2], fit.theta[3], fit.theta[4], fit.theta[5]);
  return j.dump(2) + "\n";
}

std::string PredictionCsv(const Samples& s, const Fit& fit) {
  std::string out = "t_s,v_cmd_mps,v_mps,v_pred_mps,w_cmd_radps,w_radps,w_pred_radps,part\n";
  for (std::size_t k = 0; k < s.t_s.size(); ++k) {
    out += fmt::format("{},{},{},{},{},{},{},{}\n", s.t_s[k], s.v_cmd_mps[k], s.v_mps[k],
                       fit.v_pred_mps[k], s.w_cmd_radps[k], s.w_radps[k], fit.w_pred_radps[k],
                       k < fit.fit_rows ? "fit" : "holdout");
  }
  return out;
}

}  // namespace twistbench::identify
