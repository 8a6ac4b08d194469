// velocity_input: bias plus sinusoid added to the commanded v and w (any backend)

#include <cmath>
#include <numbers>

#include "sim/disturbances/kinds.hpp"
#include "sim/disturbances/reading.hpp"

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
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Written;
    a.Visit(F(v_bias_mps, {.key = "v_bias_mps", .unit = "m/s", .doc = "any sign"}));
    a.Visit(F(w_bias_radps, {.key = "w_bias_radps", .unit = "rad/s", .doc = "any sign"}));
    a.Visit(
        F(v_amplitude_mps, {.key = "v_amplitude_mps", .unit = "m/s", .rule = Rule::kNonNegative}));
    a.Visit(F(w_amplitude_radps,
              {.key = "w_amplitude_radps", .unit = "rad/s", .rule = Rule::kNonNegative}));
    a.Visit(F(frequency_hz, {.key = "frequency_hz",
                             .unit = "Hz",
                             .rule = Rule::kPositive,
                             .doc = "required when an amplitude is not 0",
                             .fallback = "none"}));
    a.Visit(F(phase_rad, {.key = "phase_deg",
                          .unit = "deg",
                          .doc = "of the sinusoid",
                          .written = Written::kDegrees}));
  }
};

const VelocityInput& Of(const DisturbanceSpec& d) { return d.Values<VelocityInput>(); }

// the archive reads every key; the reader adds the rule between them
void Read(const MapReader& map, const DisturbanceContext&, DisturbanceSpec& spec) {
  const VelocityInput& v = ReadValues<VelocityInput>(map, spec);
  // a sinusoid needs its frequency
  if (map.Get("frequency_hz") == nullptr &&
      (v.v_amplitude_mps != 0.0 || v.w_amplitude_radps != 0.0)) {
    map.errors().Add(map.node().source, map.Path("frequency_hz"),
                     "missing required key when an amplitude is not 0");
  }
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
      .doc =
          "Adds bias + amplitude * sin(2 pi f (t - `start_s`) + phase) to the commanded v and w.",
      .schema = SchemaOf<VelocityInput>,
      .key_rows = KeyRowsOf<VelocityInput>,
      .read = Read,
      .values = ValuesOf<VelocityInput>,
      .is_no_op = IsNoOp,
      .twist = Twist,
  };
  return kind;
}

}  // namespace twistbench::disturbances
