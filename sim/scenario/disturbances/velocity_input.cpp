// velocity_input: bias plus sinusoid added to the commanded v and w (any backend)

#include <cmath>
#include <numbers>

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace yaml_read;

struct VelocityInput {
  double v_bias_mps = 0.0;
  double w_bias_radps = 0.0;
  double v_amplitude_mps = 0.0;    ///< sinusoid amplitude on v
  double w_amplitude_radps = 0.0;  ///< sinusoid amplitude on w
  double frequency_hz = 0.0;       ///< sinusoid frequency
  double phase_rad = 0.0;
  template <typename List>
  void ListValues(List& list) const {
    list("v_bias_mps", v_bias_mps);
    list("w_bias_radps", w_bias_radps);
    list("v_amplitude_mps", v_amplitude_mps);
    list("w_amplitude_radps", w_amplitude_radps);
    list("frequency_hz", frequency_hz);
    list("phase_rad", phase_rad);
  }
};

const VelocityInput& Of(const DisturbanceSpec& d) { return d.Values<VelocityInput>(); }

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  VelocityInput v;
  ReadNumber(map, "v_bias_mps", v.v_bias_mps);
  ReadNumber(map, "w_bias_radps", v.w_bias_radps);
  ReadNumber(map, "v_amplitude_mps", v.v_amplitude_mps, Bound::kNonNegative);
  ReadNumber(map, "w_amplitude_radps", v.w_amplitude_radps, Bound::kNonNegative);
  ReadNumber(map, "frequency_hz", v.frequency_hz, Bound::kPositive);
  ReadDegrees(map, "phase_deg", v.phase_rad);
  // a sinusoid needs its frequency
  if (map.Get("frequency_hz") == nullptr &&
      (v.v_amplitude_mps != 0.0 || v.w_amplitude_radps != 0.0)) {
    map.errors().Add(map.node().source, map.Path("frequency_hz"),
                     "missing required key when an amplitude is not 0");
  }
  spec.values = v;
}

bool IsNoOp(const DisturbanceSpec& d) {
  const VelocityInput& v = Of(d);
  return v.v_bias_mps == 0.0 && v.w_bias_radps == 0.0 && v.v_amplitude_mps == 0.0 &&
         v.w_amplitude_radps == 0.0;
}

void Twist(const DisturbanceSpec& s, double t_s, Twist2& twist) {
  const VelocityInput& v = Of(s);
  const double wave =
      std::sin(2.0 * std::numbers::pi * v.frequency_hz * (t_s - s.start_s) + v.phase_rad);
  twist.v_mps += v.v_bias_mps + v.v_amplitude_mps * wave;
  twist.w_radps += v.w_bias_radps + v.w_amplitude_radps * wave;
}

}  // namespace

const DisturbanceKind& VelocityInputKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kVelocityInput,
      .name = "velocity_input",
      .keys = {"start_s", "duration_s", "v_bias_mps", "w_bias_radps", "v_amplitude_mps",
               "w_amplitude_radps", "frequency_hz", "phase_deg"},
      .read = Read,
      .values = ValuesOf<VelocityInput>,
      .is_no_op = IsNoOp,
      .twist = Twist,
  };
  return kind;
}

}  // namespace twistbench::disturbances
