// encoder_scale: a wheel's counts off by a factor, as from a worn tyre or a miscalibrated
// encoder that the odometry does not know about (any backend)

#include "sim/disturbances/kinds.hpp"

namespace twistbench::disturbances {
namespace {

struct EncoderScale {
  double scale_error = 0.0;  ///< the selected wheels count (1 + scale_error) times their rotation
  template <typename Archive>
  void Serialize(Archive& a) {
    using schema::F, schema::Rule, schema::Need;
    a.Visit(F(
        scale_error,
        {.key = "scale_error", .rule = Rule::kIn, .lo = -0.5, .hi = 0.5, .need = Need::kRequired}));
  }
};

const EncoderScale& Of(const DisturbanceSpec& d) { return d.Values<EncoderScale>(); }

bool IsNoOp(const DisturbanceSpec& d) { return Of(d).scale_error == 0.0; }

double CountFactor(const DisturbanceSpec& d, std::mt19937_64&) { return 1.0 + Of(d).scale_error; }

}  // namespace

const DisturbanceKind& EncoderScaleKind() {
  static const DisturbanceKind kind{
      .type = DisturbanceType::kEncoderScale,
      .name = "encoder_scale",
      .wheel = true,
      .doc =
          "The wheel counts (1 + `scale_error`) times its rotation: a worn tyre or a miscalibrated "
          "encoder that the odometry does not know about.",
      .schema = SchemaOf<EncoderScale>,
      .key_rows = KeyRowsOf<EncoderScale>,
      .read = ReadDeclared<EncoderScale>,
      .values = ValuesOf<EncoderScale>,
      .is_no_op = IsNoOp,
      .count_factor = CountFactor,
  };
  return kind;
}

}  // namespace twistbench::disturbances
