#pragma once
/// The paper's trajectory-tracking controllers: eq. (11) with the super-twisting law
/// (12)-(14) and the conventional SMC baselines, all sharing s, ke, A and B.

#include <array>
#include <cmath>
#include <memory>
#include <string>

#include "controller/control_law.hpp"
#include "controller/error_model.hpp"
#include "controller/law_names.hpp"  // generated from controller/laws/
#include "controller/schema_field.hpp"
#include "controller/types.hpp"

namespace twistbench {

/// How the integral in s (eq. 14) starts.
enum class IntegralInit {
  kZero,                ///< integral(0) = 0, so s(0) = e(0) (the paper)
  kCancelInitialError,  ///< integral(0) = -e(0) / ke, so s(0) = 0
};

constexpr std::array<schema::Named<IntegralInit>, 2> YamlNames(IntegralInit) {
  return {
      {{"zero", IntegralInit::kZero}, {"cancel_initial_error", IntegralInit::kCancelInitialError}}};
}

/// Optional saturation of the command; infinity means no limit. The rate limits let the
/// controller know what a firmware with acceleration ramps passes: the command moves from the
/// previous period's by at most dv_max_mps2 Ts and dw_max_radps2 Ts, so (with the firmware's
/// TransAccel/RotAccel) the robot reaches each command within its period and the integral
/// and sigma, frozen while a limit acts, do not wind up against the ramps.
struct CommandLimits {
  double v_max_mps = INFINITY;        ///< |v_c| limit
  double w_max_radps = INFINITY;      ///< |w_c| limit
  double wheel_max_radps = INFINITY;  ///< |omega_R|, |omega_L| limit (both scaled together)
  double dv_max_mps2 = INFINITY;      ///< |v_c(k) - v_c(k-1)| / Ts limit
  double dw_max_radps2 = INFINITY;    ///< |w_c(k) - w_c(k-1)| / Ts limit

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule;
    a.Visit(F(v_max_mps,
              {.key = "v_max_mps", .unit = "m/s", .rule = Rule::kPositive, .doc = "|v_c| limit"}));
    a.Visit(
        F(w_max_radps,
          {.key = "w_max_radps", .unit = "rad/s", .rule = Rule::kPositive, .doc = "|w_c| limit"}));
    a.Visit(F(wheel_max_radps, {.key = "wheel_max_radps",
                                .unit = "rad/s",
                                .rule = Rule::kPositive,
                                .doc = "each wheel's speed limit, both scaled together"}));
    a.Visit(F(dv_max_mps2, {.key = "dv_max_mps2",
                            .unit = "m/s^2",
                            .rule = Rule::kPositive,
                            .doc = "limit on the change of v_c from one period to the next, "
                                   "per second: the firmware's TransAccel keeps the command "
                                   "within what the ramps pass"}));
    a.Visit(F(dw_max_radps2, {.key = "dw_max_radps2",
                              .unit = "rad/s^2",
                              .rule = Rule::kPositive,
                              .doc = "limit on the change of w_c per second (RotAccel)"}));
  }
};

/// Controller parameters; defaults are the paper's (Section IV).
struct ControllerConfig {
  std::string type = "stsmc";  ///< the law of u1: a name of ControlLaws() (control_law.hpp)
  double period_s = 0.1;       ///< Ts, control period
  double d_m = 0.2;            ///< d, offset of the controlled point
  std::array<double, 2> ke = {1.25, 0.35};              ///< ke = diag(ke1, ke2), 1/s
  std::array<double, 4> k = {0.05, 0.1, 0.004, 0.005};  ///< STSMC k1..k4
  std::array<double, 2> smc_gain = {0.1, 0.1};          ///< K of the SMC laws, per channel
  std::array<double, 2> boundary_layer = {0.05, 0.05};  ///< Phi of smc_bl, per channel (> 0)
  IntegralInit integral_init = IntegralInit::kZero;
  CommandLimits limits;

  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need, schema::ReadBy;
    a.Visit(F(type, {.key = "type",
                     .doc = "the law of u1 ([control laws](#control-laws))",
                     .type = ControlLawChoices(),
                     .need = Need::kRequired,
                     .read_by = ReadBy::kOwnCode}));
    a.Visit(F(period_s, {.key = "period_s",
                         .unit = "s",
                         .rule = Rule::kPositive,
                         .doc = "Ts, the control period"}));
    a.Visit(F(d_m, {.key = "d_m",
                    .unit = "m",
                    .rule = Rule::kPositive,
                    .doc = "d, the offset of the controlled point"}));
    a.Visit(F(ke, {.key = "ke",
                   .unit = "1/s",
                   .rule = Rule::kNonNegative,
                   .doc = "ke = diag(ke1, ke2) of s"}));
    a.Visit(F(k, {.key = "k", .rule = Rule::kNonNegative, .doc = "STSMC's k1..k4"}));
    a.Visit(F(smc_gain,
              {.key = "K", .rule = Rule::kNonNegative, .doc = "K of the SMC laws, per channel"}));
    a.Visit(F(
        boundary_layer,
        {.key = "boundary_layer", .rule = Rule::kPositive, .doc = "Phi of `smc_bl`, per channel"}));
    a.Visit(F(integral_init, {
                                 .key = "integral_init",
                                 .doc = "how the integral of s starts: zero, so s(0) = e(0) (the "
                                        "paper), or -e(0)/ke, so s(0) = 0 (needs ke > 0 on both "
                                        "channels)",
                             }));
    a.Visit(F(limits, {.key = "limits",
                       .doc = "each key optional, an absent key means no limit. While any limit "
                              "acts the integral and sigma are frozen (anti-windup)",
                       .fallback = "no limits"}));
  }
};

/// Everything one controller update computed, for the recorder.
struct ControlOutput {
  TrackingError error;            ///< e and the geometry at t_k
  std::array<double, 2> s{};      ///< sliding variable at t_k
  std::array<double, 2> sigma{};  ///< the law's state at t_k (STSMC's sigma; else zero)
  std::array<double, 2> u1{};     ///< the law's output (0 for a law that gives the command)
  Twist2 command_unsaturated;     ///< u_c of eq. (11) before limits
  Twist2 command;                 ///< u_c after limits (what is sent)
  WheelSpeeds wheels;             ///< eq. (18) of `command`
  bool saturated = false;         ///< a limit was active this period
};

/// Discrete-time tracking controller. Call Update() once per period Ts with the feedback pose
/// and the reference at t_k; the integral and sigma advance by forward Euler after the command
/// of the period is computed, and freeze while a limit is active (anti-windup).
class TrackingController {
 public:
  /// Preconditions: a registered law (or `law`, a law from outside, made), period_s > 0,
  /// d_m > 0, ke >= 0 (> 0 with kCancelInitialError), boundary_layer > 0,
  /// formation.Lh_d_m >= 0, geometry positive.
  TrackingController(const ControllerConfig& config, const FormationConfig& formation,
                     const DriveGeometry& geometry, std::unique_ptr<ControlLaw> law = nullptr);

  /// Forgets all state (integral, sigma, held bearing, the previous command).
  void Reset();

  /// One control period at t_k. Throws ControlLawError when the law cannot go on.
  ControlOutput Update(const Pose2& robot, const ReferenceSample& reference);

  const ControllerConfig& config() const { return config_; }

 private:
  ControllerConfig config_;
  ErrorModel error_model_;
  DriveGeometry geometry_;
  bool started_ = false;
  std::unique_ptr<ControlLaw> law_;   // u1 and its state
  std::array<double, 2> integral_{};  // integral of e, per channel
  Twist2 last_command_;               // the previous period's command (rest before the first)
};

}  // namespace twistbench
