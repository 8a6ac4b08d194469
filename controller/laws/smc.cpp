// Conventional sliding-mode control, u1 = -K sign(s): the paper's baseline (same s, ke, A,
// B^-1 as the super-twisting law).
#include <array>

#include "controller/control_law.hpp"
#include "controller/tracking_controller.hpp"

namespace twistbench::laws {

namespace {

class Smc final : public ControlLaw {
 public:
  explicit Smc(const std::array<double, 2>& gain) : gain_(gain) {}
  double Output(int i, double s) const override { return -gain_[i] * Sign(s); }

 private:
  std::array<double, 2> gain_;  // K per channel
};

}  // namespace

const ControlLawInfo& SmcLaw() {
  static const ControlLawInfo law{
      .name = "smc",
      .doc = "conventional SMC: u1 = -K sign(s)",
      .make = [](const ControllerConfig& config) -> std::unique_ptr<ControlLaw> {
        return std::make_unique<Smc>(config.smc_gain);
      }};
  return law;
}

}  // namespace twistbench::laws
