// velocity_input: bias plus sinusoid added to the commanded v and w (any backend)

#include <cmath>
#include <numbers>

#include "sim/scenario/disturbances/kinds.hpp"
#include "sim/scenario/disturbances/reading.hpp"

namespace twistbench::disturbances {
namespace {

using namespace scenario_internal;

void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  ReadNumber(map, "v_bias_mps", spec.v_bias_mps);
  ReadNumber(map, "w_bias_radps", spec.w_bias_radps);
  ReadNumber(map, "v_amplitude_mps", spec.v_amplitude_mps, Bound::kNonNegative);
  ReadNumber(map, "w_amplitude_radps", spec.w_amplitude_radps, Bound::kNonNegative);
  ReadNumber(map, "frequency_hz", spec.frequency_hz, Bound::kPositive);
  ReadDegrees(map, "phase_deg", spec.phase_rad);
  // a sinusoid needs its frequency
  if (map.Get("frequency_hz") == nullptr &&
      (spec.v_amplitude_mps != 0.0 || spec.w_amplitude_radps != 0.0)) {
    map.errors().Add(map.node().source, map.Path("frequency_hz"),
                     "missing required key when an amplitude is not 0");
  }
}

bool IsNoOp(const DisturbanceSpec& spec) {
  return spec.v_bias_mps == 0.0 && spec.w_bias_radps == 0.0 && spec.v_amplitude_mps == 0.0 &&
         spec.w_amplitude_radps == 0.0;
}

void Twist(const DisturbanceSpec& s, double t_s, Twist2& twist) {
  const double wave =
      std::sin(2.0 * std::numbers::pi * s.frequency_hz * (t_s - s.start_s) + s.phase_rad);
  twist.v_mps += s.v_bias_mps + s.v_amplitude_mps * wave;
  twist.w_radps += s.w_bias_radps + s.w_amplitude_radps * wave;
}

}  // namespace

const DisturbanceKind& VelocityInputKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kVelocityInput,
      .name = "velocity_input",
      .keys = {"start_s", "duration_s", "v_bias_mps", "w_bias_radps", "v_amplitude_mps",
               "w_amplitude_radps", "frequency_hz", "phase_deg"},
      .read = Read,
      .is_no_op = IsNoOp,
      .twist = Twist,
  };
  return kind;
}

}  // namespace twistbench::disturbances
