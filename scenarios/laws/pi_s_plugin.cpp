// scenarios/laws/pi_s.py as a plugin, built out of tree against the installed package's ABI
// (docs/plugin_laws.md): proportional-integral on s, per channel
//
//     u1 = -kp s + sigma,   d sigma/dt = -ki s
//
// The same arithmetic as the Python class, so the two give the same log to the bit
// (tests/sim/plugin_law_test.cpp). Built by twistbench's own build as `pi_s_plugin` and by
// tests/consumer against the installed package.
#include <array>

#include "sim/laws/law_plugin.hpp"

namespace {

class PiS {
 public:
  explicit PiS(const nlohmann::json& params)
      : kp_(params.value("kp", 0.1)), ki_(params.value("ki", 0.005)) {}

  std::array<double, 2> Update(const twistbench_law_input& x) const {
    return {-kp_ * x.s[0] + sigma_[0], -kp_ * x.s[1] + sigma_[1]};
  }
  // after a period that no limit cut (anti-windup), by forward Euler
  void Advance(const twistbench_law_input& x) {
    for (int i = 0; i < 2; ++i) sigma_[i] -= x.period_s * ki_ * x.s[i];
  }
  std::array<double, 2> Sigma() const { return sigma_; }

 private:
  double kp_, ki_;
  std::array<double, 2> sigma_{};
};

}  // namespace

TWISTBENCH_LAW_PLUGIN(PiS, "pi_s")
