// The super-twisting law, eqs. (12)-(13), per channel:
//   u1 = -k1 sign(s) |s|^(1/2) - k2 s + sigma,   d sigma/dt = -k3 sign(s) - k4 s
#include <array>
#include <cmath>

#include "controller/control_law.hpp"
#include "controller/tracking_controller.hpp"

namespace twistbench::laws {

namespace {

class Stsmc final : public ControlLaw {
 public:
  explicit Stsmc(const std::array<double, 4>& k) : k_(k) {}
  double Output(int i, double s) const override {
    return -k_[0] * Sign(s) * std::sqrt(std::abs(s)) - k_[1] * s + sigma_[i];
  }
  void Advance(int i, double s, double period_s) override {
    sigma_[i] += period_s * (-k_[2] * Sign(s) - k_[3] * s);
  }
  void Reset() override { sigma_ = {}; }
  double State(int i) const override { return sigma_[i]; }

 private:
  std::array<double, 4> k_;        // k1..k4
  std::array<double, 2> sigma_{};  // per channel
};

}  // namespace

const ControlLawInfo& StsmcLaw() {
  static const ControlLawInfo law{
      .name = "stsmc",
      .doc = "super twisting, eqs. (12)-(13): u1 = -k1 sign(s) |s|^1/2 - k2 s + sigma",
      .make = [](const ControllerConfig& config) -> std::unique_ptr<ControlLaw> {
        return std::make_unique<Stsmc>(config.k);
      }};
  return law;
}

}  // namespace twistbench::laws
