// Sliding-mode control with a boundary layer, u1 = -K sat(s / Phi): the fair baseline that
// trades the sign's chattering for a band of width Phi around s = 0 (same s, ke, A, B^-1).
#include <algorithm>
#include <array>

#include "controller/control_law.hpp"
#include "controller/tracking_controller.hpp"

namespace twistbench::laws {

namespace {

class SmcBoundaryLayer final : public ControlLaw {
 public:
  SmcBoundaryLayer(const std::array<double, 2>& gain, const std::array<double, 2>& layer)
      : gain_(gain), layer_(layer) {}
  double Output(int i, double s) const override {
    return -gain_[i] * std::clamp(s / layer_[i], -1.0, 1.0);
  }

 private:
  std::array<double, 2> gain_;   // K per channel
  std::array<double, 2> layer_;  // Phi per channel
};

}  // namespace

const ControlLawInfo& SmcBlLaw() {
  static const ControlLawInfo law{
      .name = "smc_bl",
      .doc = "SMC with a boundary layer: u1 = -K sat(s / Phi)",
      .make = [](const ControllerConfig& config) -> std::unique_ptr<ControlLaw> {
        return std::make_unique<SmcBoundaryLayer>(config.smc_gain, config.boundary_layer);
      }};
  return law;
}

}  // namespace twistbench::laws
