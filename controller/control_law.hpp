#pragma once
/// The law that makes u1 of eq. (11), behind one interface. TrackingController keeps what every
/// law shares (the error model, s, ke, A, B^-1, the limits and the anti-windup); a built-in law
/// sees only s, per channel, and its own state. Each built-in law is one file in
/// controller/laws/, named as the law (`smc_bl.cpp` is `controller.type: smc_bl`), which defines
/// its ControlLawInfo, `const ControlLawInfo& SmcBlLaw()` in namespace laws; the table of them
/// (ControlLaws()) is generated from the file names (controller/CMakeLists.txt), the only list
/// of the laws. A law from outside (a Python class, a plugin: sim/laws/) sees the whole period
/// (LawInput) and may return the command itself; it is handed to TrackingController made.

#include <array>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "controller/error_model.hpp"
#include "controller/types.hpp"

namespace twistbench {

struct ControllerConfig;

/// Everything the controller knows at t_k, before the law's output: what a law from outside
/// is given each period.
struct LawInput {
  double t_s = 0.0;                      ///< t_k
  double period_s = 0.0;                 ///< Ts
  const TrackingError* error = nullptr;  ///< e = [Lh_e, phi_e], the geometry (Lh, phi, ...), A
  std::array<double, 2> s{};             ///< eq. (14)
  std::array<double, 2> integral{};      ///< the integral of e in s
  std::array<double, 2> ke{};            ///< the gains of s
  double d_m = 0.0;                      ///< d, the offset of the controlled point
  Pose2 robot;                           ///< the feedback pose
  ReferenceSample reference;             ///< q_d, v_d, w_d at t_k
  Twist2 last_command;                   ///< the previous period's command, after limits
};

/// What a law's output is: u1, which eq. (11) turns into the command (the built-in laws; a
/// law of s that shares the paper's A and B^-1), or the command (v, w) itself (a law of its
/// own, with the same limits and anti-windup after it).
enum class LawOutputKind { kU1, kCommand };

/// One period's output: u1 or (v, w) by the law's kind, and its state as the log shows it.
struct LawOutput {
  std::array<double, 2> value{};
  std::array<double, 2> sigma{};
};

/// A law that cannot go on (an external law raised, returned the wrong thing, or died): the
/// runner ends the run as failed with what() as its reason.
class ControlLawError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  /// u1 of `channel` (0: Lh, 1: phi) at the sliding variable s.
  virtual double Output(int /*channel*/, double /*s*/) const { return 0.0; }
  /// Advances the law's own state after the period's command, by forward Euler over period_s;
  /// not called while a limit acts (anti-windup).
  virtual void Advance(int /*channel*/, double /*s*/, double /*period_s*/) {}
  /// Forgets the state.
  virtual void Reset() {}
  /// The state the log shows as sigma (STSMC's integral term; 0 for laws without one).
  virtual double State(int /*channel*/) const { return 0.0; }

  /// Whether Evaluate gives u1 or the command.
  virtual LawOutputKind output_kind() const { return LawOutputKind::kU1; }
  /// The period's output and the state before it; by default per channel, State then Output
  /// at s. May throw ControlLawError.
  virtual LawOutput Evaluate(const LawInput& in) {
    LawOutput out;
    for (int i = 0; i < 2; ++i) {
      out.sigma[i] = State(i);
      out.value[i] = Output(i, in.s[i]);
    }
    return out;
  }
  /// After a period whose command no limit cut (anti-windup): by default Advance per channel.
  /// May throw ControlLawError.
  virtual void Commit(const LawInput& in) {
    for (int i = 0; i < 2; ++i) Advance(i, in.s[i], in.period_s);
  }
};

struct ControlLawInfo {
  const char* name;  ///< as `controller.type` writes it
  const char* doc;   ///< one line
  std::unique_ptr<ControlLaw> (*make)(const ControllerConfig&);
};

/// Every law, in file-name order, as scenarios, studies and the docs list them.
std::span<const ControlLawInfo> ControlLaws();

/// `controller.type` of a law written in Python, which the runner makes from the scenario's
/// `controller.python` (sim/laws/) and hands to TrackingController.
inline constexpr std::string_view kPythonLawType = "python";
/// `controller.type` of a law built out of tree, a shared library the runner loads from the
/// scenario's `controller.plugin` (sim/laws/).
inline constexpr std::string_view kPluginLawType = "plugin";

/// The law of that name, or nullptr.
const ControlLawInfo* FindControlLaw(std::string_view name);

}  // namespace twistbench
