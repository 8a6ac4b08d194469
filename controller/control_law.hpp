#pragma once
/// The law that makes u1 of eq. (11), behind one interface. TrackingController keeps what every
/// law shares (the error model, s, ke, A, B^-1, the limits and the anti-windup); a law sees
/// only s, per channel, and its own state. Each law is one file in controller/laws/, named as
/// the law (`smc_bl.cpp` is `controller.type: smc_bl`), which defines its ControlLawInfo,
/// `const ControlLawInfo& SmcBlLaw()` in namespace laws; the table of them (ControlLaws()) is
/// generated from the file names (controller/CMakeLists.txt), the only list of the laws.

#include <memory>
#include <span>
#include <string_view>

namespace twistbench {

struct ControllerConfig;

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  /// u1 of `channel` (0: Lh, 1: phi) at the sliding variable s.
  virtual double Output(int channel, double s) const = 0;
  /// Advances the law's own state after the period's command, by forward Euler over period_s;
  /// not called while a limit acts (anti-windup).
  virtual void Advance(int /*channel*/, double /*s*/, double /*period_s*/) {}
  /// Forgets the state.
  virtual void Reset() {}
  /// The state the log shows as sigma (STSMC's integral term; 0 for laws without one).
  virtual double State(int /*channel*/) const { return 0.0; }
};

struct ControlLawInfo {
  const char* name;  ///< as `controller.type` writes it
  const char* doc;   ///< one line
  std::unique_ptr<ControlLaw> (*make)(const ControllerConfig&);
};

/// Every law, in file-name order, as scenarios, studies and the docs list them.
std::span<const ControlLawInfo> ControlLaws();

/// The law of that name, or nullptr.
const ControlLawInfo* FindControlLaw(std::string_view name);

}  // namespace twistbench
