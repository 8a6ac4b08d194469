// Feedback linearisation alone: u1 = 0, so de/dt = -ke e. The reference of what the sliding
// terms add.
#include "controller/control_law.hpp"

namespace twistbench::laws {

namespace {

class FeedbackLinearization final : public ControlLaw {
 public:
  double Output(int, double) const override { return 0.0; }
};

}  // namespace

const ControlLawInfo& FlLaw() {
  static const ControlLawInfo law{
      .name = "fl",
      .doc = "feedback linearisation alone: u1 = 0",
      .make = [](const ControllerConfig&) -> std::unique_ptr<ControlLaw> {
        return std::make_unique<FeedbackLinearization>();
      }};
  return law;
}

}  // namespace twistbench::laws
